// The tissue's depth map inside a sphere around the instrument tip (the thesis's stage 2): the sphere of
// radius R about the tip, known from the trocars, projects to a circle about the tip's pixel of radius
// ~ f R / Z_tip; only there is the disparity computed, and only tissue pixels (not the instrument's, from
// the segmentation) are re-projected, Z = f B / d, X = (u - cx) Z / f, Y = (v - cy) Z / f, and kept
// when the point lies inside the sphere.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/tissue/stereo_disparity.h"

namespace st::vision {

struct TipSphereOptions {
  // Sphere radius about the tip, mm: the tissue a grasper deforms when it presses (a few times the
  // dent's width) without reaching unrelated structures.
  double radius_mm = 15.0;
  // Pixels of the instrument mask grown by this many px are left out: block matching fattens the nearer
  // shaft by about a block (9 px) into the tissue beside it.
  int instrument_margin_px = 8;
  std::string Check() const;
};

struct TipDepthMap {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // the tip's pixel
  double radius_px = 0;                                  // the sphere's image radius
  cv::Rect region;          // the circle's bounding box, clipped to the image
  cv::Mat depth_mm;         // CV_32F of the image's size, z of the tissue in the left camera frame; NaN elsewhere
  int valid_pixels = 0;
  std::optional<double> median_depth_mm;
};

// The circle (centre, radius, bounding box) of the sphere about tip_in_camera; nullopt when the tip is
// behind the camera or the circle misses the image.
std::optional<TipDepthMap> TipSphereRegion(const PinholeCamera& left, const Eigen::Vector3d& tip_in_camera, const TipSphereOptions& options);

// Depth inside the tip sphere of a rectified pair (left camera = the rectified camera; rectification
// keeps fx = fy). instrument_mask: CV_8U of the image size, non-zero on instruments in the left view, or
// empty. right_instrument_mask: the same for the right view, or empty: a left pixel whose match x - d
// falls on the instrument in the right view is half-occluded (the shaft, nearer than the tissue, hides
// its partner), and its disparity is the matcher's guess, so it is left out. A shaft rising towards the
// lens hides a band some tens of pixels wide beside itself. Throws std::invalid_argument for bad inputs;
// returns nullopt as TipSphereRegion does.
std::optional<TipDepthMap> TipSphereDepth(const cv::Mat& left, const cv::Mat& right, const cv::Mat& instrument_mask, const cv::Mat& right_instrument_mask,
                                          const PinholeCamera& camera, double baseline_mm, const Eigen::Vector3d& tip_in_camera,
                                          const StereoDisparity& disparity, const TipSphereOptions& options);

}  // namespace st::vision
