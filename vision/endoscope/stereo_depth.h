// Depth of a stereo tip from its two image positions: calibrated triangulation, and the empirical
// depth-disparity models of Dockter, Sweet and Kowalewski (IROS 2014), fitted with Ceres from
// calibration samples (tip pixel, disparity, known depth).
//
// Triangulation: the tip rays from both camera centres, in the left camera frame; the 3D point is the
// midpoint of their closest points (it minimises the summed squared distances to both rays).
//
// Models (x, y: left tip pixel; disp: |tip_left - tip_right|, pixels; Z in mm):
//   kPower       Z = a1 disp^a2 + a3 x + a4 y + a5                                   (the webcam model)
//   kExponential disp_o = b . [x y x^2 xy y^2 x^3 x^2y xy^2 y^3],  Z = c0 exp(c1 (disp - disp_o))
//                (the endoscope model; the paper's constant b0 is absorbed by c0, since
//                 c0 exp(c1 (disp - b0 - ...)) = c0 exp(-c1 b0) exp(c1 (disp - ...)), so it is dropped to
//                 keep the problem well posed)
// Pixel coordinates enter the polynomials normalised by the image size (x / width, y / height) so that
// the cubic terms are of order one and the fit is well conditioned.
// Fitting minimises sum (Z_model - Z)^2 with Ceres (Levenberg-Marquardt, automatic derivatives), from an
// initial guess taken from the pinhole relation Z = f B / disp.
// The 3D tip from a model depth: X = (x - cx) Z / fx, Y = (y - cy) Z / fy on the undistorted left pixel.
//
// Thread-safety: StereoCamera and DepthModel are values; const use from several threads is safe.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vision/camera/camera_model.h"

namespace st::vision {

struct StereoCamera {
  PinholeCamera left, right;
  Eigen::Isometry3d right_from_left = Eigen::Isometry3d::Identity();  // mm
  double baseline_mm() const { return right_from_left.translation().norm(); }
  std::string Check() const;
};

// Reads the right camera and the extrinsics from an OpenCV FileStorage file (YAML/JSON) with the camera
// keys of camera files (image_width, image_height, camera_matrix, distortion_coefficients) for the right
// camera, plus R (3x3) and T (3x1, mm) of stereoCalibrate (x_right = R x_left + T). The left camera is
// given separately. Throws std::invalid_argument naming the file and key.
StereoCamera LoadStereoCamera(const PinholeCamera& left, const std::filesystem::path& right_and_extrinsics);

// nullopt when the rays are parallel or the point is behind either camera.
std::optional<Eigen::Vector3d> TriangulateMidpoint(const StereoCamera& stereo, const Eigen::Vector2d& left_px,
                                                   const Eigen::Vector2d& right_px);

struct DepthSample {
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero();
  double disparity_px = 0;
  double depth_mm = 0;
};

enum class DepthModelKind { kPower, kExponential };

struct DepthModel {
  DepthModelKind kind = DepthModelKind::kPower;
  int width = 1, height = 1;             // image size used to normalise x, y
  std::array<double, 5> a{};             // kPower
  std::array<double, 9> b{};             // kExponential, offset disparity polynomial
  std::array<double, 2> c{};             // kExponential, c0 c1
  double rms_mm = 0;                     // RMS depth residual of the fit

  // Model depth, mm; nullopt outside the model's domain (non-positive disparity for kPower).
  std::optional<double> depth_mm(const Eigen::Vector2d& left_px, double disparity_px) const;
};

// Fits the model with Ceres. Throws std::invalid_argument for fewer samples than parameters (5 or 11)
// or non-positive depths or disparities; returns nullopt when the solver does not converge.
std::optional<DepthModel> FitDepthModel(DepthModelKind kind, const std::vector<DepthSample>& samples, int width,
                                        int height, double focal_px_times_baseline_mm);

// The 3D tip in the left camera frame from a model depth.
Eigen::Vector3d PointFromDepth(const PinholeCamera& left, const Eigen::Vector2d& left_px, double depth_mm);

}  // namespace st::vision
