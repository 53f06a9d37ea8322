// Two-pass 3x3 chamfer distance transform (Borgefors 1986) with the weights OpenCV uses for DIST_L2 and
// DIST_MASK_3 (0.955 across, 1.3693 diagonally, in 16.16 fixed point as OpenCV computes them), so that
// it equals cv::distanceTransform(mask, dist, DIST_L2, 3) up to float rounding: pixels outside the image
// count as infinitely far, not as background.
//
// Why not cv::distanceTransform: the region stage transforms a dozen or more masks per frame, and each
// OpenCV call allocates its output and an integer work image, whose page faults cost as much as the
// transform itself. This one writes into a buffer the caller keeps across calls.
//
// Thread-safety: a ChamferDistance owns its buffer; use one per thread.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace st::vision {

class ChamferDistance {
 public:
  // mask: CV_8U, non-zero = foreground. Throws std::invalid_argument for another type.
  void compute(const cv::Mat& mask);
  // Foreground pixels farther than threshold_px from every background pixel: 255, else 0 (CV_8U, the
  // size of the last mask). out is reallocated only when its size or type differs.
  void farther_than(double threshold_px, cv::Mat& out) const;
  // The distance at (x, y) of the last mask, pixels.
  double at(int x, int y) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<int32_t> d_;  // (height + 2) x (width + 2), a border of "infinitely far" around the mask
};

}  // namespace st::vision
