#include "analytics/metrics/bimanual.h"

#include <algorithm>
#include <cmath>

namespace st::analytics {

namespace {

// Position and speed of a trajectory at time t by linear interpolation inside a segment. Times are asked
// in increasing order, so the cursor only moves forward.
class Sampler {
 public:
  explicit Sampler(const Trajectory& tr) : tr_(tr) {
    for (const auto& s : tr.segments) speeds_.push_back(SegmentSpeed(s, tr.rate_hz));
  }
  bool at(std::int64_t t_us, Eigen::Vector3d& p, double& speed) {
    const double dt_us = 1e6 / tr_.rate_hz;
    while (seg_ < tr_.segments.size()) {
      const auto& s = tr_.segments[seg_];
      const double x = static_cast<double>(t_us - s.t0_us) / dt_us;
      if (x < 0) return false;
      if (x <= static_cast<double>(s.size() - 1)) {
        const auto k = std::min<Eigen::Index>(static_cast<Eigen::Index>(x), s.size() - 2);
        const double w = x - static_cast<double>(k);
        p = (1 - w) * s.tip_mm.col(k) + w * s.tip_mm.col(k + 1);
        speed = (1 - w) * speeds_[seg_][k] + w * speeds_[seg_][k + 1];
        return true;
      }
      ++seg_;
    }
    return false;
  }

 private:
  const Trajectory& tr_;
  std::vector<Eigen::VectorXd> speeds_;
  std::size_t seg_ = 0;
};

}  // namespace

std::optional<BimanualMetrics> ComputeBimanual(const Trajectory& a, const Trajectory& b) {
  Sampler other(b);
  double dist = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  long long n = 0;
  double path_a = 0, path_b = 0;
  const double dt_us = 1e6 / a.rate_hz;
  for (const auto& seg : a.segments) {
    const Eigen::VectorXd speed = SegmentSpeed(seg, a.rate_hz);
    for (Eigen::Index k = 0; k < seg.size(); ++k) {
      if (k > 0) path_a += (seg.tip_mm.col(k) - seg.tip_mm.col(k - 1)).norm();
      Eigen::Vector3d pb;
      double vb = 0;
      if (!other.at(seg.t0_us + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * dt_us)), pb, vb)) continue;
      const double va = speed[k];
      dist += (seg.tip_mm.col(k) - pb).norm();
      sa += va, sb += vb, saa += va * va, sbb += vb * vb, sab += va * vb;
      ++n;
    }
  }
  if (n < 10) return std::nullopt;
  for (const auto& seg : b.segments)
    for (Eigen::Index k = 1; k < seg.size(); ++k) path_b += (seg.tip_mm.col(k) - seg.tip_mm.col(k - 1)).norm();
  BimanualMetrics m;
  m.first = a.port;
  m.second = b.port;
  const auto dn = static_cast<double>(n);
  m.mean_inter_tip_distance_mm = dist / dn;
  const double cov = sab / dn - sa / dn * sb / dn;
  const double var_a = saa / dn - sa / dn * sa / dn, var_b = sbb / dn - sb / dn * sb / dn;
  m.speed_correlation = var_a > 0 && var_b > 0 ? cov / std::sqrt(var_a * var_b) : 0.0;
  m.dominant_hand_share = path_a + path_b > 0 ? std::max(path_a, path_b) / (path_a + path_b) : 0.5;
  m.common_time_s = dn / a.rate_hz;
  return m;
}

std::optional<std::pair<std::size_t, std::size_t>> SelectBimanualPair(const std::vector<Trajectory>& trajectories) {
  std::vector<std::size_t> order(trajectories.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return trajectories[x].samples() > trajectories[y].samples();
  });
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t j = i + 1; j < order.size(); ++j)
      if (trajectories[order[i]].port != trajectories[order[j]].port && trajectories[order[j]].samples() > 0)
        return std::make_pair(std::min(order[i], order[j]), std::max(order[i], order[j]));
  return std::nullopt;
}

}  // namespace st::analytics
