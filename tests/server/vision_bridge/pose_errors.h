// Errors of tracked poses and tips against a renderer's ground truth, and quantiles of them, for the
// server tests that check the vision pipeline end to end.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "server/store/records.h"

namespace st::testing {

inline Eigen::Isometry3d FromStored(const server::store::TrocarPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.quaternion_wxyz[0], p.quaternion_wxyz[1], p.quaternion_wxyz[2], p.quaternion_wxyz[3])
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position_mm[0], p.position_mm[1], p.position_mm[2]);
  return t;
}

inline double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

inline double PositionErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

// q in [0, 1]; nearest rank. An empty list gives infinity, so that a check on it fails.
inline double QuantileOf(std::vector<double> v, double q) {
  if (v.empty()) return INFINITY;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size()) - 1, std::floor(q * static_cast<double>(v.size()))))];
}

}  // namespace st::testing
