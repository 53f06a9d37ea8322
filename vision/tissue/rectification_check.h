// Rectification check of a stereo pair: in a rectified pair corresponding points differ only along the
// rows. Features tracked from the left image into the right one (Shi-Tomasi corners, pyramidal
// Lucas-Kanade) give the vertical offset dy = y_right - y_left; its median is the constant row offset a
// slightly rotated or mis-calibrated camera leaves, and its spread says whether a constant shift is the
// whole story. ShiftRows moves the right image by -dy so the pair is row-aligned again (the thesis's
// "vertical-offset correction": the offset stays constant over time and space).
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct RectificationCheckOptions {
  int max_features = 400;          // corners tracked; a few hundred give a median to ~0.05 px
  double feature_quality = 0.01;   // Shi-Tomasi quality relative to the best corner
  int min_distance_px = 8;         // between corners, so they spread over the view
  int window_px = 21;              // Lucas-Kanade window; tissue texture is smooth at the pixel scale
  int min_matches = 30;            // fewer and the check says nothing
  // Largest |dy| the check calls rectified, px. Half a pixel degrades block matching measurably.
  double tolerance_px = 0.5;
  // A match whose row difference is further than this from the median is an outlier (occlusion, the
  // instrument's parallax against the tissue behind it), px.
  double outlier_px = 2.0;
  std::string Check() const;
};

struct RectificationCheck {
  bool measured = false;        // enough matches
  double vertical_offset_px = 0;  // median y_right - y_left
  double spread_px = 0;         // 1.4826 MAD of dy among inliers: > ~0.3 px suggests a rotation, not a shift
  int matches = 0;
  bool rectified = false;       // measured and |offset| <= tolerance
};

// left, right: 8-bit grey or BGR of one size. Throws std::invalid_argument otherwise.
RectificationCheck CheckRectification(const cv::Mat& left, const cv::Mat& right, const RectificationCheckOptions& options);

// The image moved up by offset_px rows (sub-pixel, bilinear; the rows that enter are replicated).
cv::Mat ShiftRows(const cv::Mat& image, double offset_px);

}  // namespace st::vision
