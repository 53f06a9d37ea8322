// Disparity of a rectified stereo pair in a region of interest: semi-global block matching
// (cv::StereoSGBM) of the left view against the right, optionally its right-view twin
// (cv::ximgproc::createRightMatcher) and the weighted-least-squares filter
// (cv::ximgproc::DisparityWLSFilter) that aligns the disparity's edges with the image and fills the
// holes matching leaves in half-occlusions and flat areas (optionally keeping only pixels it is confident
// of), optionally a sub-pixel refinement by 1D Lucas-Kanade on a window (subpixel_refinement.h: SGBM's
// parabola interpolation locks disparities towards integers), then a constant offset.
//
// OpenCV's matchers return CV_16S disparities scaled by 16 (4 fractional bits): every value is divided
// by 16 here, once, and never elsewhere. Only the region is matched (plus the num_disparities columns to
// its left that its pixels are matched against, and a block's margin), which is what makes dense depth
// near the tip affordable at frame rate.
//
// disparity_px = x_left - x_right + offset_px; depth Z = f B / disparity_px for a rectified pair of
// focal f (px) and baseline B (mm).
//
// Thread-safety: a StereoDisparity is immutable after construction; Compute() is const (it creates its
// OpenCV matchers per call, which are not shareable) and may be called from several threads.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "vision/tissue/subpixel_refinement.h"

namespace st::vision {

struct StereoDisparityOptions {
  // Search range, px. A 5 mm baseline with f ~ 460 px gives 23 px at 100 mm and 46 px at 50 mm; 64
  // covers down to ~36 mm, nearer than tissue is worked on.
  int min_disparity = 0;
  int num_disparities = 64;  // a multiple of 16 (OpenCV's requirement)
  // Matching block, px (odd). 9: enough of wet tissue's weak texture per block, still fine against a dent
  // some 25 px wide at 100 mm.
  int block_size = 9;
  // Smoothness penalties as multiples of channels x block^2 (OpenCV's recommended 8 and 32).
  int p1_factor = 8, p2_factor = 32;
  int uniqueness_ratio = 5;       // percent margin of the best cost over the second
  int speckle_window = 100;       // px; speckle filtering of small disparity islands
  int speckle_range = 2;          // in disparity units x 16 / 16 (OpenCV multiplies by 16 internally)
  int disp12_max_diff = 1;        // left-right check, px
  // Eight aggregation directions (OpenCV's MODE_HH) instead of five: slower, but on tissue's weak texture
  // the extra paths halve the matcher's sub-pixel bias.
  bool eight_paths = true;
  // WLS filter: on by default. lambda: smoothness (OpenCV's sample uses 8000); sigma_color: how strongly
  // image edges stop the smoothing. 3.0 rather than OpenCV's 1.5: tissue's faint texture edges must not
  // stop it (on rendered tissue at 100 mm the median disparity error falls from 0.20 to 0.11 px), the
  // instrument's strong silhouette still does.
  bool wls = true;
  double wls_lambda = 8000.0;
  double wls_sigma_color = 3.0;
  // Pixels whose WLS confidence (0..255, from the left-right consistency) is below this are dropped. The
  // filter fills half-occlusions beside the instrument by propagation; 0 keeps them, since the tip sphere
  // (tip_depth.h) already rejects points that land outside it, and dropping them halves the pixels
  // without lowering the median error on rendered scenes.
  double min_confidence = 0.0;
  // Sub-pixel refinement of the filtered disparities (on by default): on rendered tissue at 100 mm it takes
  // the tip sphere's median depth error from ~2 mm (SGBM + WLS alone) to the 1 mm. Rejected
  // windows (no texture, no convergence) become NaN.
  bool refine = true;
  SubpixelRefinementOptions refinement;
  // Constant added to every disparity, px: a toe-in of the two cameras by an angle a shifts all
  // disparities by ~f tan(a); fitted from calibration points (disparity_offset.h).
  double offset_px = 0.0;
  std::string Check() const;
};

class StereoDisparity {
 public:
  explicit StereoDisparity(StereoDisparityOptions options);  // throws std::invalid_argument
  // left, right: rectified 8-bit BGR (or grey) of one size; region: where disparities are wanted (clipped
  // to the image). Returns CV_32F of the image's size: disparity in px (offset applied) inside the region
  // where the matcher (or the WLS filter) gave one, NaN elsewhere. Throws std::invalid_argument for bad
  // images.
  cv::Mat Compute(const cv::Mat& left, const cv::Mat& right, const cv::Rect& region) const;
  const StereoDisparityOptions& options() const { return options_; }

 private:
  StereoDisparityOptions options_;
};

}  // namespace st::vision
