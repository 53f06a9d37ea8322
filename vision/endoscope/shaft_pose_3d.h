// 3D axis and tip of a cylindrical shaft of known radius from its two image borders (Agustinos and
// Voros, CARE 2015, section 2.3, after Doignon et al.).
//
// Each border and the camera centre C = 0 span a plane tangent to the cylinder; its unit normal n_i is
// the direction least aligned with the border's undistorted rays (smallest singular vector), oriented so
// that the shaft's image lies on its positive side. The axis direction is e = n1 x n2 (both planes
// contain lines parallel to the axis). A point P of the axis perpendicular to e from C satisfies
//   n1 . P = rho,   n2 . P = rho,   e . P = 0
// (the axis is at distance rho from each tangent plane, on the shaft's side), a 3x3 linear system, which
// is the paper's P = lambda m1 - rho n1 with m_i = e x n_i written without the choice of signs.
// The tip T is the point of the axis nearest the tip pixel's ray (closest points of two lines).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <optional>

#include "vision/camera/camera_model.h"
#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct ShaftPose3d {
  Eigen::Vector3d axis_point_in_camera_mm;  // P, the axis point nearest the camera centre
  Eigen::Vector3d axis_dir_in_camera;       // unit, from tip towards handle
  Eigen::Vector3d tip_in_camera_mm;
};

// Unit normal of the plane through the camera centre and an image line, oriented so that inside_px lies
// on its positive side. The line is sampled over +-half_span_px around its point (distortion makes the
// border's rays only nearly coplanar; the least-squares plane uses them all).
Eigen::Vector3d TangentPlaneNormal(const PinholeCamera& camera, const ImageLine& line, const Eigen::Vector2d& inside_px,
                                   double half_span_px);

// nullopt when the two planes are nearly parallel (shaft seen end-on or borders degenerate) or the
// axis falls behind the camera. handle_dir_px orients the axis (image direction from tip to handle).
std::optional<ShaftPose3d> ShaftPoseFromBorders(const PinholeCamera& camera, const ImageLine& border0,
                                                const ImageLine& border1, const Eigen::Vector2d& inside_px,
                                                const Eigen::Vector2d& handle_dir_px, const Eigen::Vector2d& tip_px,
                                                double shaft_radius_mm);

// The point of line (p, e) closest to the ray from the camera centre along r (closest points of two
// lines); nullopt when they are parallel.
std::optional<Eigen::Vector3d> ClosestPointOnLineToRay(const Eigen::Vector3d& p, const Eigen::Vector3d& e,
                                                       const Eigen::Vector3d& r);

// Fills the 3D fields of a track from its borders, axis and tip; leaves them empty when degenerate.
void AddShaftPose3d(const PinholeCamera& camera, double shaft_radius_mm, InstrumentTrack& track);

}  // namespace st::vision
