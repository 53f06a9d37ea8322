// Pose comparisons for tests: rotation angle between two poses and distance between their origins.
#pragma once
#include <Eigen/Geometry>

namespace st::testing {

inline double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

inline double PositionErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

// A trocar camera below a ceiling poster looking up: camera z towards the ceiling (room -z), camera x
// along room x before the yaw; then tilted about the camera's own x and y axes.
inline Eigen::Isometry3d CeilingCamera(const Eigen::Vector3d& centre_in_room, double yaw_rad, double tilt_x_rad,
                                       double tilt_y_rad) {
  Eigen::Isometry3d room_from_camera = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d looking_up = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  room_from_camera.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * looking_up *
                              Eigen::AngleAxisd(tilt_x_rad, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(tilt_y_rad, Eigen::Vector3d::UnitY());
  room_from_camera.translation() = centre_in_room;
  return room_from_camera;
}

}  // namespace st::testing
