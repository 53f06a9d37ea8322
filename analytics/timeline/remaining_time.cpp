#include "analytics/timeline/remaining_time.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace st::analytics {

std::string RemainingTimeOptions::Check() const {
  if (!(interval > 0 && interval < 1)) return "interval must be in (0, 1)";
  if (!(min_within_log_sd > 0)) return "min_within_log_sd must be positive";
  return "";
}

namespace {

struct Pace {
  double shift = 0.0;     // a_hat
  double variance = 0.0;  // v
};

double WithinVariance(const LogNormal& d, double tau2, double floor_sd) {
  return std::max(d.log_sd * d.log_sd - tau2, floor_sd * floor_sd);
}

Pace EstimatePace(const ProcedureModel& model, const TimelinePosition& pos, double floor_sd) {
  const double tau2 = model.procedure_effect_sd * model.procedure_effect_sd;
  if (tau2 <= 0) return {};
  double num = 0, den = 1.0 / tau2;
  for (const auto& [k, seconds] : pos.completed) {
    if (k < 0 || k >= static_cast<int>(model.phases.size())) continue;
    const auto& d = model.phases[k].duration;
    const double w = WithinVariance(d, tau2, floor_sd);
    num += (std::log(std::max(seconds, 1.0)) - d.log_mean) / w;
    den += 1.0 / w;
  }
  return {num / den, 1.0 / den};
}

LogNormal Shifted(const LogNormal& d, const Pace& pace, double tau2, double floor_sd) {
  if (tau2 <= 0) return d;
  return {d.log_mean + pace.shift, std::sqrt(WithinVariance(d, tau2, floor_sd) + pace.variance)};
}

void AddBernoulli(double presence, double mean, double variance, RemainingMoments* out) {
  out->mean_s += presence * mean;
  out->variance_s2 += presence * (variance + mean * mean) - presence * presence * mean * mean;
}

}  // namespace

RemainingMoments PredictRemainingMoments(const ProcedureModel& model, const TimelinePosition& pos,
                                         const RemainingTimeOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  const int n = static_cast<int>(model.phases.size());
  RemainingMoments out;
  if (pos.phase < 0 || pos.phase >= n) {
    model.total.ResidualMoments(pos.elapsed_total_s, &out.mean_s, &out.variance_s2);
    return out;
  }
  const double tau2 = model.procedure_effect_sd * model.procedure_effect_sd;
  const double floor_sd = options.min_within_log_sd;
  const Pace pace = EstimatePace(model, pos, floor_sd);
  const PhaseModel& cur = model.phases[pos.phase];
  double m = 0, v = 0;
  if (!pos.in_gap) {
    Shifted(cur.duration, pace, tau2, floor_sd).ResidualMoments(pos.elapsed_in_segment_s, &m, &v);
    out.mean_s += m;
    out.variance_s2 += v;
    const LogNormal g = Shifted(cur.gap, pace, tau2, floor_sd);
    AddBernoulli(cur.gap_presence, g.Mean(), g.Variance(), &out);
  } else {
    Shifted(cur.gap, pace, tau2, floor_sd).ResidualMoments(pos.elapsed_in_segment_s, &m, &v);
    out.mean_s += m;
    out.variance_s2 += v;
  }
  // Future phases: unvisited ones after the current, and unvisited ones that the current jumped over.
  std::set<int> visited(pos.visited.begin(), pos.visited.end());
  visited.insert(pos.phase);
  int max_before = -1;
  for (int k : pos.visited) {
    if (k == pos.phase) break;
    max_before = std::max(max_before, k);
  }
  for (int j = 0; j < n; ++j) {
    if (visited.count(j)) continue;
    // Phases before the first one seen were skipped (or happened before the recording), not pending.
    if (!(j > pos.phase || (max_before >= 0 && j > max_before && j < pos.phase))) continue;
    const auto& p = model.phases[j];
    const LogNormal d = Shifted(p.duration, pace, tau2, floor_sd);
    const LogNormal g = Shifted(p.gap, pace, tau2, floor_sd);
    const double dm = d.Mean(), dv = d.Variance();
    const double gm = p.gap_presence * g.Mean();
    const double gv = p.gap_presence * (g.Variance() + g.Mean() * g.Mean()) - gm * gm;
    AddBernoulli(p.presence, dm + gm, dv + gv, &out);
  }
  return out;
}

RemainingTime SummariseRemaining(const RemainingMoments& mom, const RemainingTimeOptions& options) {
  RemainingTime out;
  out.mean_s = mom.mean_s;
  if (!(mom.mean_s > 1e-6)) return out;
  const LogNormal fit = LogNormal::FromMoments(mom.mean_s, mom.variance_s2);
  out.median_s = fit.Median();
  const double tail = (1 - options.interval) / 2;
  out.low_s = fit.Quantile(tail);
  out.high_s = fit.Quantile(1 - tail);
  return out;
}

RemainingMoments MixRemaining(const std::vector<std::pair<double, RemainingMoments>>& parts) {
  double wsum = 0, m = 0, m2 = 0;
  for (const auto& [w, mom] : parts) {
    wsum += w;
    m += w * mom.mean_s;
    m2 += w * (mom.variance_s2 + mom.mean_s * mom.mean_s);
  }
  if (!(wsum > 0)) throw std::invalid_argument("remaining-time mixture with no weight");
  m /= wsum;
  m2 /= wsum;
  return {m, std::max(m2 - m * m, 0.0)};
}

}  // namespace st::analytics
