#include "vision/geometry/ceiling_pose.h"

#include <algorithm>
#include <cmath>

namespace st::vision {

Eigen::Isometry3d LookingUpPose(const Eigen::Vector3d& centre_in_room, double yaw_rad, double tilt_x_rad, double tilt_y_rad) {
  Eigen::Matrix3d base;
  base << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_x_rad, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(tilt_y_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               base;
  t.translation() = centre_in_room;
  return t;
}

double RotationErrorRad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d d = a.linear().transpose() * b.linear();
  return std::acos(std::clamp(0.5 * (d.trace() - 1.0), -1.0, 1.0));
}

double TranslationErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return (a.translation() - b.translation()).norm(); }

}  // namespace st::vision
