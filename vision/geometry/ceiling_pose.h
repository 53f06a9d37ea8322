// Camera poses looking up at the ceiling, built from a centre and three angles, as tests, benchmarks and
// motion generators describe them.
//
// room_from_camera = Rz(yaw) * Rx(tilt_x) * Ry(tilt_y) * B, with B the camera looking straight up (camera
// x = room x, camera y = -room y, camera z = -room z, i.e. towards the ceiling) and the tilts about the
// room axes through the camera centre.
// Thread-safety: pure functions.
#pragma once
#include <Eigen/Geometry>

namespace st::vision {

Eigen::Isometry3d LookingUpPose(const Eigen::Vector3d& centre_in_room, double yaw_rad, double tilt_x_rad, double tilt_y_rad);

// Angle of the rotation between two poses, radians, and the distance between their origins, mm.
double RotationErrorRad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double TranslationErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace st::vision
