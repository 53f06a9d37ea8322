// Sub-pixel refinement of block-matching disparities by 1D Lucas-Kanade (Gauss-Newton) on a window.
// SGBM interpolates its matching costs with a parabola, which biases sub-pixel disparities towards
// integers ("pixel locking", Shimizu & Okutomi 2001; Stein, Huynh & Gevrey 2006): on tissue at 100 mm
// with a 5 mm baseline its 0.2-0.4 px errors are 1-2 mm of depth. The standard fix is to minimise the
// photometric difference directly over a continuous disparity, starting from the matcher's:
//
//   E(d) = sum_{(x,y) in W} ( R(x - d, y) - b - L(x, y) )^2,  b = mean_W R(x - d) - mean_W L (brightness)
//   Gauss-Newton: J = dR/dx (x - d, y) (zero-mean over W), r = R(x - d) - b - L,
//   d <- d + sum(J r) / sum(J J), a few iterations.
//
// The pair is rectified, so the shift is along the row only and R, dR/dx are interpolated in x alone
// (cubic, since linear interpolation itself pulls sub-pixel estimates back towards the samples). Windows
// without texture along x (sum J^2 small) or whose estimate moves more than max_step_px from the
// matcher's, or does not converge, are rejected (NaN), optionally after a retry with a larger window: there the matcher's guess cannot be confirmed.
//
// Thread-safety: free function on values; safe from several threads.
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct SubpixelRefinementOptions {
  // Window half-size, px: 5 (11 x 11), about a block of the matcher (9) plus a margin; large enough for
  // tissue's weak texture, small against a dent some 25 px wide at 100 mm.
  int half_window_px = 5;
  // Gauss-Newton iterations; converged when a step is below converged_px.
  int iterations = 20;
  double converged_px = 0.01;
  // Largest move from the matcher's disparity, px: its errors are well under a pixel where it is right;
  // more means the window locked onto another structure.
  double max_step_px = 1.0;
  // Minimum RMS gradient along x over the window, grey levels per px (8-bit scale): below it the window
  // has too little texture to place a shift (the sensor noise of ~2 levels dominates).
  double min_gradient = 1.5;
  // A window rejected (weak texture, no convergence) is tried again at this half-size, px; 0: no retry,
  // the default: on rendered tissue at 100 mm a retry at 8 (17 x 17) adds a fifth more pixels but they are
  // noisier (tip-sphere median 0.29 -> 0.33 mm, and a false indentation at the 90th percentile).
  int fallback_half_window_px = 0;
  std::string Check() const;
};

// left, right: rectified 8-bit grey or BGR of one size; disparity_px: CV_32F of that size (x_left -
// x_right, no offset), NaN where unknown. Refines disparities inside region (clipped) and returns a copy
// with them replaced (rejected windows NaN; outside the region unchanged). Throws std::invalid_argument
// for bad images or options.
cv::Mat RefineDisparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& disparity_px, const cv::Rect& region,
                        const SubpixelRefinementOptions& options);

}  // namespace st::vision
