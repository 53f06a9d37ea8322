// Shared by the endoscope scene tests: the median of errors, and a smooth instrument sweep with the tip
// from 50 to 150 mm deep and the shaft leaving the view towards the upper right.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace st::testing {

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[v.size() / 2];
}

struct SweepPose {
  Eigen::Vector3d tip_in_camera_mm;
  Eigen::Vector3d dir_to_handle;  // unit
};

inline SweepPose Sweep(int i, int n) {
  const double s = static_cast<double>(i) / std::max(1, n - 1);
  const double z = 50.0 + 100.0 * s;
  const double yaw = -0.5 + 0.3 * std::cos(2 * s);
  return {Eigen::Vector3d((-0.10 + 0.08 * std::sin(3 * s)) * z, (0.08 - 0.06 * s) * z, z),
          Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -0.35).normalized()};
}

}  // namespace st::testing
