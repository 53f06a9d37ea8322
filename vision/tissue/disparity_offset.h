// The constant disparity offset of a stereo laparoscope, from calibration points of known depth (the
// thesis's experiment: markers at measured distances). With the cameras toed in by a small angle a, every
// measured disparity is short of the true f B / Z by about f tan(a), whatever the depth; the offset is
// the median of (f B / Z_i - d_i) over the points, robust to a mismatched point or two.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace st::vision {

struct DisparityCalibrationPoint {
  double measured_disparity_px = 0;  // as the matcher gave it (after the factor 16), no offset
  double depth_mm = 0;               // known depth along the optical axis
};

struct DisparityOffsetFit {
  double offset_px = 0;     // add to measured disparities
  double spread_px = 0;     // 1.4826 MAD of the residuals: > ~0.2 px means the offset is not constant
  int points = 0;
};

// Calibration points from a frame of a target at known depth (depth_mm: CV_32F per pixel, e.g. a plane
// measured with a ruler, or the renderer's truth): the median disparity and median depth of each patch of
// patch_px square on a grid x grid lattice over the region; patches with fewer than half their pixels
// valid are skipped. disparity_px: CV_32F without offset, NaN where invalid (StereoDisparity with
// offset_px = 0).
std::vector<DisparityCalibrationPoint> SampleCalibrationPoints(const cv::Mat& disparity_px, const cv::Mat& depth_mm, const cv::Rect& region,
                                                               int grid, int patch_px);

// focal_px: the rectified focal length; baseline_mm > 0. Throws std::invalid_argument for fewer than 3
// points, non-positive depths or non-finite disparities.
DisparityOffsetFit FitDisparityOffset(const std::vector<DisparityCalibrationPoint>& points, double focal_px, double baseline_mm);

}  // namespace st::vision
