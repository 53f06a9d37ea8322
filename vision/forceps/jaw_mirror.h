// The other jaw's tip predicted from one, by the 3D jaw model with a known shaft axis: both jaws of length L
// pivot at the joint J, opened symmetrically about the axis a in one plane, so with T1 one tip in 3D the
// other is its mirror through the axis point M = J - L cos(t/2) a, where cos(t/2) = -(T1 - J).a / L:
//   T2 = 2 M - T1.
// T1 is where the viewing ray q r of the tip's pixel meets the sphere |X - J| = L:
//   q = r.J +- sqrt((r.J)^2 - |J|^2 + L^2),
// two solutions (the jaw tilted towards or away from the camera), hence two predictions; the ray's point
// nearest J when it misses the sphere (a jaw a little too long in the image).
// Thread-safety: a free function on values; safe from any thread.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "vision/camera/camera_model.h"

namespace st::vision {

// The image points of the other tip, one per solution in front of the camera whose half-opening is below
// max_opening_rad / 2. joint_in_camera, axis_in_camera (unit, joint towards the shaft): the fitted 3D model.
std::vector<Eigen::Vector2d> MirrorTipPx(const PinholeCamera& camera, const Eigen::Vector3d& joint_in_camera, const Eigen::Vector3d& axis_in_camera,
                                         double jaw_length_mm, const Eigen::Vector2d& tip_px, double max_opening_rad);

}  // namespace st::vision
