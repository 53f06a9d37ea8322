// Shared by the endoscope scene tests: the median of errors, and a smooth instrument sweep with the tip
// from 50 to 150 mm deep and the shaft leaving the view towards the upper right.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vision/render/laparoscope_renderer.h"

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

// Frame i of n of the sweep: one grasper with the given jaws, the blur and noise of a video laparoscope.
inline st::vision::LaparoscopeFrameSpec SweepFrame(int i, int n, double jaw_opening_rad, double roll_rad = 0.0) {
  const SweepPose pose = Sweep(i, n);
  st::vision::LaparoscopeFrameSpec spec;
  st::vision::LaparoscopeInstrument ins;
  ins.tip_in_scene = pose.tip_in_camera_mm;
  ins.axis_in_scene = pose.dir_to_handle;
  ins.jaw_opening_rad = jaw_opening_rad;
  ins.roll_rad = roll_rad;
  spec.instruments.push_back(ins);
  spec.imaging.blur_sigma_px = 0.7;
  spec.imaging.noise_sigma = 3.0;
  return spec;
}

}  // namespace st::testing
