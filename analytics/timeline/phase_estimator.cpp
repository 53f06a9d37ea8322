#include "analytics/timeline/phase_estimator.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace st::analytics {

std::string PhaseEstimatorOptions::Check() const {
  if (!(step_s > 0)) return "step_s must be positive";
  if (!(max_phase_s >= step_s)) return "max_phase_s must be at least step_s";
  if (!(unlisted_type_probability > 0 && unlisted_type_probability < 1)) return "unlisted_type_probability must be in (0, 1)";
  if (!(probability_floor > 0 && probability_floor < 0.5)) return "probability_floor must be in (0, 0.5)";
  if (!(emission_weight > 0 && emission_weight <= 1)) return "emission_weight must be in (0, 1]";
  if (!(backward_probability >= 0 && backward_probability < 1)) return "backward_probability must be in [0, 1)";
  return "";
}

PhaseEstimator::PhaseEstimator(const ProcedureModel& model, PhaseEstimatorOptions options)
    : model_(&model), options_(options) {
  if (const auto e = options_.Check(); !e.empty()) throw std::invalid_argument(e);
  if (const auto e = model.Check(); !e.empty()) throw std::invalid_argument(e);
  const int n = static_cast<int>(model.phases.size());
  const double dt = options_.step_s;
  for (const auto& p : model.phases) {
    const double gm = p.gap_presence * p.gap.Mean();
    const double gv = p.gap_presence * (p.gap.Variance() + p.gap.Mean() * p.gap.Mean()) - gm * gm;
    const LogNormal span = LogNormal::FromMoments(p.duration.Mean() + gm, p.duration.Variance() + gv);
    const int bins = std::clamp(static_cast<int>(std::ceil(std::min(span.Quantile(0.999), options_.max_phase_s) / dt)) + 1,
                                2, static_cast<int>(std::ceil(options_.max_phase_s / dt)) + 1);
    std::vector<double> h(bins);
    for (int d = 0; d < bins; ++d) {
      const double s0 = 1 - span.Cdf(d * dt), s1 = 1 - span.Cdf((d + 1) * dt);
      h[d] = s0 > 1e-12 ? std::clamp((s0 - s1) / s0, 1e-6, 1.0) : 1.0;
    }
    h.back() = std::clamp(h.back(), 1e-4, 0.5);
    hazard_.push_back(std::move(h));
  }
  transition_.assign(n, std::vector<double>(n, 0.0));
  for (int k = 0; k < n; ++k) {
    double carry = 1.0, forward = 0.0;
    for (int j = k + 1; j < n; ++j) {
      transition_[k][j] = carry * model.phases[j].presence;
      forward += transition_[k][j];
      carry *= 1 - model.phases[j].presence;
    }
    const double back = k > 0 ? options_.backward_probability : 0.0;
    if (forward > 0) {
      for (int j = k + 1; j < n; ++j) transition_[k][j] *= (1 - back) / forward;
      for (int j = 0; j < k; ++j) transition_[k][j] += back / k;
    } else {
      // The last phase has nowhere to go but back: it is left only by the (rare) backward move, so
      // its time-in-phase keeps counting instead of renewing.
      std::fill(hazard_[k].begin(), hazard_[k].end(), std::max(back, 1e-9));
      for (int j = 0; j < k; ++j) transition_[k][j] = 1.0 / k;
      if (k == 0) transition_[k][k] = 1.0;
    }
  }
  initial_.assign(n, 0.0);
  double carry = 1.0;
  for (int k = 0; k < n; ++k) {
    initial_[k] = carry * model.phases[k].presence;
    carry *= 1 - model.phases[k].presence;
  }
  Reset();
}

void PhaseEstimator::Reset() {
  alpha_.clear();
  for (const auto& h : hazard_) alpha_.emplace_back(h.size(), 0.0);
  live_.assign(hazard_.size(), 0);
  steps_ = 0;
}

double PhaseEstimator::Emission(int k, const std::vector<std::string>& types) const {
  if (types.empty() && !options_.empty_step_informative) return 1.0;
  const auto& sig = model_->phases[k].signature;
  const double lo = options_.probability_floor, hi = 1 - lo;
  double e = 1.0;
  for (const auto& [type, prob] : sig) {
    const bool present = std::find(types.begin(), types.end(), type) != types.end();
    const double p = std::clamp(prob, lo, hi);
    e *= present ? p : 1 - p;
  }
  for (const auto& t : types)
    if (!sig.count(t)) e *= options_.unlisted_type_probability;
  return std::pow(e, options_.emission_weight);
}

void PhaseEstimator::Step(const std::vector<std::string>& types_in_use) {
  std::vector<std::string> types;
  for (const auto& t : types_in_use)
    if (!t.empty() && std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
  const int n = static_cast<int>(alpha_.size());
  if (steps_ == 0) {
    for (int k = 0; k < n; ++k) {
      alpha_[k][0] = initial_[k];
      live_[k] = 1;
    }
  } else {
    std::vector<double> exit(n, 0.0);
    for (int k = 0; k < n; ++k) {
      auto& a = alpha_[k];
      const auto& h = hazard_[k];
      const std::size_t last = a.size() - 1, top = live_[k];
      if (top == 0) continue;
      double out = 0, stay_last = 0;
      std::size_t d = top - 1;
      if (d == last) {
        out += a[last] * h[last];
        stay_last = a[last] * (1 - h[last]);
        --d;
      }
      for (std::size_t i = d + 1; i-- > 0;) {
        out += a[i] * h[i];
        a[i + 1] = a[i] * (1 - h[i]);
      }
      a[last] += stay_last;
      a[0] = 0.0;
      exit[k] = out;
      live_[k] = std::min(top + 1, a.size());
    }
    for (int j = 0; j < n; ++j) {
      double in = 0;
      for (int k = 0; k < n; ++k) in += exit[k] * transition_[k][j];
      alpha_[j][0] = in;
      live_[j] = std::max<std::size_t>(live_[j], 1);
    }
  }
  double total = 0;
  for (int k = 0; k < n; ++k) {
    const double e = Emission(k, types);
    for (std::size_t d = 0; d < live_[k]; ++d) {
      alpha_[k][d] *= e;
      total += alpha_[k][d];
    }
  }
  if (!(total > 0) || !std::isfinite(total)) {
    // Every state ruled out (cannot happen with floored probabilities, kept as a guard): restart.
    for (int k = 0; k < n; ++k) {
      std::fill(alpha_[k].begin(), alpha_[k].end(), 0.0);
      alpha_[k][0] = 1.0 / n;
      live_[k] = 1;
    }
    total = 1.0;
  }
  for (int k = 0; k < n; ++k) {
    auto& a = alpha_[k];
    for (std::size_t d = 0; d < live_[k]; ++d) a[d] /= total;
    while (live_[k] > 0 && a[live_[k] - 1] < 1e-14) a[--live_[k]] = 0.0;
  }
  ++steps_;
}

PhaseEstimate PhaseEstimator::Estimate() const {
  PhaseEstimate out;
  if (steps_ == 0) return out;
  const int n = static_cast<int>(alpha_.size());
  out.posterior.assign(n, 0.0);
  out.elapsed_s.assign(n, 0.0);
  for (int k = 0; k < n; ++k) {
    double p = 0, m = 0;
    for (std::size_t d = 0; d < live_[k]; ++d) {
      p += alpha_[k][d];
      m += alpha_[k][d] * (static_cast<double>(d) + 1.0) * options_.step_s;
    }
    out.posterior[k] = p;
    out.elapsed_s[k] = p > 0 ? m / p : 0.0;
  }
  out.phase = static_cast<int>(std::max_element(out.posterior.begin(), out.posterior.end()) - out.posterior.begin());
  out.confidence = out.posterior[out.phase];
  out.elapsed_in_phase_s = out.elapsed_s[out.phase];
  return out;
}

}  // namespace st::analytics
