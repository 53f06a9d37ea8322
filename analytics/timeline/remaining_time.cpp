#include "analytics/timeline/remaining_time.h"

#include "analytics/timeline/empirical_remaining.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace st::analytics {

std::string RemainingTimeOptions::Check() const {
  if (!(interval > 0 && interval < 1)) return "interval must be in (0, 1)";
  if (!(min_within_log_sd > 0)) return "min_within_log_sd must be positive";
  if (!(empirical_prior_weight > 0)) return "empirical_prior_weight must be positive";
  if (empirical_prior_points < 1) return "empirical_prior_points must be at least 1";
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

// Laws of the phase durations given the completed ones (first visits), by Gaussian conditioning of
// the log durations on the model's shrunk correlation (file comment).
std::vector<LogNormal> ConditionedLaws(const ProcedureModel& model, const TimelinePosition& pos, double floor_sd) {
  const int n = static_cast<int>(model.phases.size());
  std::vector<LogNormal> laws;
  for (const auto& p : model.phases) laws.push_back(p.duration);
  std::vector<int> c;
  std::vector<double> x;
  for (const auto& [k, seconds] : pos.completed) {
    if (k < 0 || k >= n || std::find(c.begin(), c.end(), k) != c.end()) continue;
    c.push_back(k);
    x.push_back(std::log(std::max(seconds, 1.0)));
  }
  if (c.empty()) return laws;
  const double w = model.correlation_weight;
  auto cov = [&](int i, int j) {
    const double r = i == j ? 1.0 : w * model.log_correlation[i][j];
    return r * model.phases[i].duration.log_sd * model.phases[j].duration.log_sd;
  };
  const int m = static_cast<int>(c.size());
  Eigen::MatrixXd cc(m, m);
  Eigen::VectorXd dx(m);
  for (int a = 0; a < m; ++a) {
    dx(a) = x[a] - model.phases[c[a]].duration.log_mean;
    for (int b = 0; b < m; ++b) cc(a, b) = cov(c[a], c[b]);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(cc);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return laws;
  for (int j = 0; j < n; ++j) {
    if (std::find(c.begin(), c.end(), j) != c.end()) continue;
    Eigen::VectorXd jc(m);
    for (int a = 0; a < m; ++a) jc(a) = cov(j, c[a]);
    const Eigen::VectorXd g = ldlt.solve(jc);
    laws[j].log_mean += g.dot(dx);
    laws[j].log_sd = std::sqrt(std::max(cov(j, j) - g.dot(jc), floor_sd * floor_sd));
  }
  return laws;
}

// Raw moments E[X], E[X^2], E[X^3] of one independent term of the sum.
struct Raw {
  double m[3] = {0, 0, 0};
};

// Y + B' Z with B' ~ Bernoulli(q), all independent.
Raw PlusMaybe(const Raw& y, double q, const Raw& z) {
  return {{y.m[0] + q * z.m[0], y.m[1] + 2 * q * y.m[0] * z.m[0] + q * z.m[1],
           y.m[2] + 3 * q * (y.m[1] * z.m[0] + y.m[0] * z.m[1]) + q * z.m[2]}};
}

// Adds B X, B ~ Bernoulli(p), by its cumulants (cumulants of independent terms add).
void AddTerm(double p, const Raw& x, RemainingMoments* out) {
  const double m1 = p * x.m[0], m2 = p * x.m[1], m3 = p * x.m[2];
  out->mean_s += m1;
  out->variance_s2 += m2 - m1 * m1;
  out->third_s3 += m3 - 3 * m2 * m1 + 2 * m1 * m1 * m1;
}

Raw Residual(const LogNormal& d, double elapsed) {
  Raw r;
  d.ResidualRawMoments(elapsed, r.m);
  return r;
}

// A phase's (or its gap's) duration law: the fitted log-normal `law`, or, with a kernel bandwidth, the
// log-normal kernel mixture over the learned outcomes, sum_i w_i LogNormal(ln d_i + shift, h) with
// shift = law.log_mean - fitted log mean (the pace or correlation shift) and h = scale x Silverman's
// 1.06 s n^(-1/5). Given D > e the mixture's weights become w_i S_i(e), so the residual's moments stay
// closed form; a phase past every kernel's bulk falls to the tail rule of its longest one.
Raw LawResidual(const PhaseModel& phase, bool gap, const LogNormal& law, double elapsed, double scale) {
  if (!(scale > 0) || phase.outcomes.size() < 2) return Residual(law, elapsed);
  const LogNormal& fitted = gap ? phase.gap : phase.duration;
  double n = 0;
  for (const auto& o : phase.outcomes) n += (gap ? o.gap_s : o.duration_s) > 0 ? o.weight : 0.0;
  if (!(n > 0)) return Residual(law, elapsed);
  const double h = scale * 1.06 * fitted.log_sd * std::pow(n, -0.2);
  const double shift = law.log_mean - fitted.log_mean;
  Raw out;
  double wsum = 0;
  LogNormal longest{-1e300, h};
  for (const auto& o : phase.outcomes) {
    const double d = gap ? o.gap_s : o.duration_s;
    if (!(d > 0)) continue;
    const LogNormal k{std::log(std::max(d, 1.0)) + shift, h};
    if (k.log_mean > longest.log_mean) longest = k;
    const double w = o.weight * (elapsed > 0 ? 1 - k.Cdf(elapsed) : 1.0);
    if (!(w > 0)) continue;
    const Raw r = Residual(k, elapsed);
    for (int i = 0; i < 3; ++i) out.m[i] += w * r.m[i];
    wsum += w;
  }
  if (wsum < 1e-12 * n) return Residual(longest, elapsed);
  for (double& m : out.m) m /= wsum;
  return out;
}

}  // namespace

RemainingTime PredictRemaining(const ProcedureModel& model, const TimelinePosition& position,
                               const RemainingTimeOptions& options) {
  if (model.empirical_remaining)
    if (const auto empirical = PredictRemainingEmpirical(model, position, options)) return empirical->time;
  return SummariseRemaining(ParametricRemainingMoments(model, position, options), options);
}

RemainingMoments PredictRemainingMoments(const ProcedureModel& model, const TimelinePosition& position,
                                         const RemainingTimeOptions& options) {
  if (model.empirical_remaining)
    if (const auto empirical = PredictRemainingEmpirical(model, position, options)) return empirical->moments;
  return ParametricRemainingMoments(model, position, options);
}

RemainingMoments ParametricRemainingMoments(const ProcedureModel& model, const TimelinePosition& pos,
                                            const RemainingTimeOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  const int n = static_cast<int>(model.phases.size());
  RemainingMoments out;
  // In the lead-in before the first phase: its residual, then every phase still to come.
  const bool lead_in = pos.phase < 0 && pos.in_gap && model.lead_in_presence > 0;
  if ((pos.phase < 0 || pos.phase >= n) && !lead_in) {
    AddTerm(1.0, Residual(model.total, pos.elapsed_total_s), &out);
    return out;
  }
  const double tau2 = model.procedure_effect_sd * model.procedure_effect_sd;
  const double floor_sd = options.min_within_log_sd;
  const Pace pace = EstimatePace(model, pos, floor_sd);
  const bool correlated = model.correlation_weight > 0 && static_cast<int>(model.log_correlation.size()) == n;
  const std::vector<LogNormal> laws = correlated ? ConditionedLaws(model, pos, floor_sd) : std::vector<LogNormal>{};
  auto duration = [&](int j) { return correlated ? laws[j] : Shifted(model.phases[j].duration, pace, tau2, floor_sd); };
  const double h = model.kernel_bandwidth_scale;
  if (lead_in) {
    AddTerm(1.0, Residual(model.lead_in, pos.elapsed_in_segment_s), &out);
  } else if (const PhaseModel& cur = model.phases[pos.phase]; !pos.in_gap) {
    AddTerm(1.0, LawResidual(cur, false, duration(pos.phase), pos.elapsed_in_segment_s, h), &out);
    AddTerm(cur.gap_presence, LawResidual(cur, true, Shifted(cur.gap, pace, tau2, floor_sd), 0.0, h), &out);
  } else {
    AddTerm(1.0, LawResidual(cur, true, Shifted(cur.gap, pace, tau2, floor_sd), pos.elapsed_in_segment_s, h), &out);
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
    const Raw d = LawResidual(p, false, duration(j), 0.0, h);
    AddTerm(p.presence, PlusMaybe(d, p.gap_presence, LawResidual(p, true, Shifted(p.gap, pace, tau2, floor_sd), 0.0, h)), &out);
  }
  return out;
}

RemainingTime SummariseRemaining(const RemainingMoments& mom, const RemainingTimeOptions& options) {
  RemainingTime out;
  out.mean_s = mom.mean_s;
  if (!(mom.mean_s > 1e-6)) return out;
  const double tail = (1 - options.interval) / 2;
  const double sd = std::sqrt(std::max(mom.variance_s2, 0.0));
  if (options.match_skewness && mom.third_s3 > 0 && sd > 1e-9) {
    // Shifted log-normal c + exp(N(mu, s^2)) with the same mean, variance and skewness gamma:
    //   gamma^2 = (w + 2)^2 (w - 1), w = e^{s^2};  scale a = sd / sqrt(w (w - 1));  c = mean - a sqrt(w).
    const double gamma = mom.third_s3 / (sd * sd * sd);
    double lo = 1.0, hi = 2.0;
    while ((hi + 2) * (hi + 2) * (hi - 1) < gamma * gamma) hi *= 2;
    for (int i = 0; i < 60; ++i) {
      const double w = (lo + hi) / 2;
      ((w + 2) * (w + 2) * (w - 1) < gamma * gamma ? lo : hi) = w;
    }
    const double w = std::max((lo + hi) / 2, 1.0 + 1e-12);
    const double s = std::sqrt(std::log(w));
    const double a = sd / std::sqrt(w * (w - 1));
    const double c = mom.mean_s - a * std::sqrt(w);
    auto quantile = [&](double p) { return std::max(c + a * std::exp(s * NormalQuantile(p)), 0.0); };
    out.median_s = quantile(0.5);
    out.low_s = quantile(tail);
    out.high_s = quantile(1 - tail);
    return out;
  }
  const LogNormal fit = LogNormal::FromMoments(mom.mean_s, mom.variance_s2);
  out.median_s = fit.Median();
  out.low_s = fit.Quantile(tail);
  out.high_s = fit.Quantile(1 - tail);
  return out;
}

RemainingMoments MixRemaining(const std::vector<std::pair<double, RemainingMoments>>& parts) {
  double wsum = 0, m = 0, m2 = 0, m3 = 0;
  for (const auto& [w, mom] : parts) {
    const double mu = mom.mean_s, var = mom.variance_s2;
    wsum += w;
    m += w * mu;
    m2 += w * (var + mu * mu);
    m3 += w * (mom.third_s3 + 3 * mu * var + mu * mu * mu);
  }
  if (!(wsum > 0)) throw std::invalid_argument("remaining-time mixture with no weight");
  m /= wsum;
  m2 /= wsum;
  m3 /= wsum;
  const double var = std::max(m2 - m * m, 0.0);
  return {m, var, m3 - 3 * m * var - m * m * m};
}

}  // namespace st::analytics
