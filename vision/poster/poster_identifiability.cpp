#include "vision/poster/poster_identifiability.h"

#include <cmath>

#include "vision/poster/poster_design.h"

namespace st::vision {
namespace {

double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

struct Placement {
  Eigen::Vector2d offset;  // j's centre in i's frame (x along i's arm 0), mm
  double angle;            // j's arm 0 direction relative to i's, radians
};

Placement Relative(const Eigen::Vector2d& ci, double theta_i, const Eigen::Vector2d& cj, double theta_j) {
  const Eigen::Vector2d d = cj - ci;
  const double c = std::cos(theta_i), s = std::sin(theta_i);
  return {{c * d.x() + s * d.y(), -s * d.x() + c * d.y()}, WrapAngle(theta_j - theta_i)};
}

int Hamming(const CrossCode& a, const CrossCode& b) {
  int d = 0;
  for (size_t m = 0; m < 4; ++m) d += a[m] != b[m];
  return d;
}

}  // namespace

std::vector<ConfusablePair> FindConfusablePairs(const PosterMap& map, const IdentifiabilityOptions& o) {
  const int n = static_cast<int>(map.crosses.size());
  const int max_misread = o.count_one_arm_misreads ? 1 : 0;
  // For each cross, which crosses (and arm shifts) its observed code could be read as. Reading cross i's
  // physical arm m as cross k's arm (m + r) puts k's frame at i's arm-0 direction minus r quarter turns,
  // i.e. the believed frame of k has its arm 0 at theta_k + r * 90 degrees relative to the true i frame.
  struct Reading {
    int k, r;
  };
  std::vector<std::vector<Reading>> readings(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      for (int r = 0; r < 4; ++r)
        if (Hamming(map.crosses[static_cast<size_t>(i)].arm_colours, RotateCode(map.crosses[static_cast<size_t>(k)].arm_colours, r)) <= max_misread)
          readings[static_cast<size_t>(i)].push_back({k, r});

  std::vector<ConfusablePair> out;
  for (int i = 0; i < n; ++i) {
    const auto& ci = map.crosses[static_cast<size_t>(i)];
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const auto& cj = map.crosses[static_cast<size_t>(j)];
      const Placement truth = Relative(ci.centre_mm, ci.orientation_rad, cj.centre_mm, cj.orientation_rad);
      for (const auto& ri : readings[static_cast<size_t>(i)])
        for (const auto& rj : readings[static_cast<size_t>(j)]) {
          if (ri.k == rj.k) continue;
          if (ri.k == i && rj.k == j && ri.r == 0 && rj.r == 0) continue;  // the true reading
          const auto& ck = map.crosses[static_cast<size_t>(ri.k)];
          const auto& cl = map.crosses[static_cast<size_t>(rj.k)];
          const Placement other = Relative(ck.centre_mm, ck.orientation_rad + ri.r * M_PI_2, cl.centre_mm, cl.orientation_rad + rj.r * M_PI_2);
          const double dp = (truth.offset - other.offset).norm();
          const double da = std::abs(WrapAngle(truth.angle - other.angle));
          if (dp < o.position_tolerance_mm && da < o.angle_tolerance_rad) out.push_back({i, j, ri.k, rj.k, dp});
        }
    }
  }
  return out;
}

}  // namespace st::vision
