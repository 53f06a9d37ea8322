#include "analytics/timeline/empirical_remaining.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::analytics {

namespace {

// Residual D - e of D ~ law given D > e, at probability p of the conditional law.
double ResidualQuantile(const LogNormal& law, double elapsed, double p) {
  const double below = elapsed > 0 ? law.Cdf(elapsed) : 0.0;
  if (1 - below < 1e-9) {
    double mean = 0, variance = 0;
    law.ResidualMoments(elapsed, &mean, &variance);
    return -mean * std::log1p(-p);  // exponential tail with the asymptotic mean residual life
  }
  const double q = below + p * (1 - below);
  return std::max(law.Quantile(std::min(q, 1 - 1e-12)) - elapsed, 0.0);
}

struct Point {
  double value, weight;
};

double WeightedQuantile(const std::vector<Point>& sorted, double total, double p) {
  double acc = 0;
  for (const auto& pt : sorted) {
    acc += pt.weight;
    if (acc >= p * total) return pt.value;
  }
  return sorted.back().value;
}

}  // namespace

std::optional<EmpiricalRemaining> PredictRemainingEmpirical(const ProcedureModel& model, const TimelinePosition& pos,
                                                            const RemainingTimeOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  if (pos.phase < 0 || pos.phase >= static_cast<int>(model.phases.size())) return std::nullopt;
  const PhaseModel& cur = model.phases[pos.phase];
  if (cur.outcomes.empty()) return std::nullopt;
  const double e = pos.elapsed_in_segment_s;
  const LogNormal& law = pos.in_gap ? cur.gap : cur.duration;
  const int m = options.empirical_prior_points;
  std::vector<double> residuals(m);
  for (int i = 0; i < m; ++i) residuals[i] = ResidualQuantile(law, e, (i + 0.5) / m);

  std::vector<Point> points;
  points.reserve(cur.outcomes.size() * (m + 1));
  double all = 0, survivors = 0;
  for (const auto& o : cur.outcomes) all += o.weight;
  const double prior_each = options.empirical_prior_weight / (m * all);
  for (const auto& o : cur.outcomes) {
    const double lasted = pos.in_gap ? o.gap_s : o.duration_s;
    const double future = pos.in_gap ? o.after_s : o.gap_s + o.after_s;
    if (lasted > e) {
      points.push_back({lasted - e + future, o.weight});
      survivors += o.weight;
    }
    for (double r : residuals) points.push_back({r + future, o.weight * prior_each});
  }
  const double total = survivors + options.empirical_prior_weight;
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.value < b.value; });
  EmpiricalRemaining out;
  double mean = 0;
  for (const auto& pt : points) mean += pt.weight * pt.value;
  mean /= total;
  double second = 0, third = 0;
  for (const auto& pt : points) {
    const double d = pt.value - mean;
    second += pt.weight * d * d;
    third += pt.weight * d * d * d;
  }
  out.moments = {mean, second / total, third / total};
  const double tail = (1 - options.interval) / 2;
  out.time.mean_s = mean;
  out.time.median_s = WeightedQuantile(points, total, 0.5);
  out.time.low_s = WeightedQuantile(points, total, tail);
  out.time.high_s = WeightedQuantile(points, total, 1 - tail);
  return out;
}

}  // namespace st::analytics
