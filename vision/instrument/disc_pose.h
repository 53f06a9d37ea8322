// The disc marker's pose from its rim, constrained to an instrument axis through the trocar's pivot.
//
// Parameters p = (tilt_x, tilt_y, s): the axis u = normalise(tan tilt_x, tan tilt_y, 1) in the trocar
// frame (instrument_geometry.h) and the disc centre c = s u. A rim edge point seen along the undistorted
// normalised ray n = (x, y, 1) meets the disc plane {X : (X - c).u = 0} at X = n (c.u)/(n.u) (camera frame,
// c and u mapped by camera_from_trocar); its residual is (|X - c| - r) f / c_z with r the radius of the
// edge (the inner edge of the black rim): the radial miss in mm, scaled to pixels at the disc's depth.
// Minimised with a Cauchy loss (the shaft's and a hand's edges are outliers) on a subsample of the rays,
// then by least squares on every inlier.
// The pivot constraint removes the two-fold ambiguity of a circle's pose from one ellipse (the two conic
// solutions differ in the normal; only one normal points through the pivot), so the solver starts from a
// single guess: the ellipse centre's ray at the depth its size gives.
//
// Thread-safety: a free function on values.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace st::vision {

struct DiscPoseOptions {
  double max_tilt_rad = 0.17;     // bound on each tilt angle (10 degrees; trocars allow a few)
  double loss_scale_px = 1.0;     // Cauchy scale: edge noise after JPEG is a fraction of a pixel
  double outlier_px = 2.0;        // residuals beyond this are dropped before the second solve
  int max_iterations = 40;
  std::string Check() const;
};

struct DiscPoseFit {
  double tilt_x_rad = 0, tilt_y_rad = 0, s_mm = 0;  // the parameters above
  double rms_px = 0;                                 // of the inliers
  std::vector<bool> inlier;                          // per rim ray
  int inliers = 0;
};

// rim_rays: undistorted normalised coordinates of rim edge points; edge_radius_mm: the radius they lie on;
// init_centre_in_camera: a guess of the disc centre; focal_px: to express residuals in pixels.
// nullopt when fewer than 8 rays or the solve fails. Throws std::invalid_argument for bad options.
std::optional<DiscPoseFit> FitDiscPose(const std::vector<Eigen::Vector2d>& rim_rays, double edge_radius_mm,
                                       const Eigen::Isometry3d& camera_from_trocar,
                                       const Eigen::Vector3d& init_centre_in_camera, double focal_px,
                                       const DiscPoseOptions& options = {});

}  // namespace st::vision
