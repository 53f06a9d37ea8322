#include "vision/endoscope/chamfer_distance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

constexpr int kShift = 16;
// OpenCV's DIST_L2 3x3 metrics (distance.cpp, getDistanceTransformMask) in its fixed point.
const int32_t kAcross = static_cast<int32_t>(std::lround(0.955 * (1 << kShift)));
const int32_t kDiagonal = static_cast<int32_t>(std::lround(1.3693 * (1 << kShift)));
// Far enough that two diagonal steps cannot overflow.
constexpr int32_t kFar = INT32_MAX / 4;

}  // namespace

void ChamferDistance::compute(const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8U) throw std::invalid_argument("ChamferDistance needs a CV_8U mask");
  width_ = mask.cols;
  height_ = mask.rows;
  const int stride = width_ + 2;
  d_.assign(static_cast<size_t>(stride) * static_cast<size_t>(height_ + 2), kFar);
  // Forward pass: from the upper-left neighbours.
  for (int y = 0; y < height_; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    int32_t* row = d_.data() + static_cast<size_t>(y + 1) * stride + 1;
    const int32_t* up = row - stride;
    for (int x = 0; x < width_; ++x) {
      if (!m[x]) {
        row[x] = 0;
        continue;
      }
      int32_t v = std::min(up[x - 1] + kDiagonal, up[x] + kAcross);
      v = std::min(v, up[x + 1] + kDiagonal);
      row[x] = std::min(v, row[x - 1] + kAcross);
    }
  }
  // Backward pass: from the lower-right neighbours.
  for (int y = height_ - 1; y >= 0; --y) {
    int32_t* row = d_.data() + static_cast<size_t>(y + 1) * stride + 1;
    const int32_t* down = row + stride;
    for (int x = width_ - 1; x >= 0; --x) {
      int32_t v = row[x];
      if (v == 0) continue;
      v = std::min(v, down[x + 1] + kDiagonal);
      v = std::min(v, down[x] + kAcross);
      v = std::min(v, down[x - 1] + kDiagonal);
      row[x] = std::min(v, row[x + 1] + kAcross);
    }
  }
}

void ChamferDistance::farther_than(double threshold_px, cv::Mat& out) const {
  out.create(height_, width_, CV_8U);
  const double fixed = threshold_px * (1 << kShift);
  const int32_t t = fixed >= kFar ? kFar : static_cast<int32_t>(std::floor(std::max(fixed, -1.0)));
  const int stride = width_ + 2;
  for (int y = 0; y < height_; ++y) {
    const int32_t* row = d_.data() + static_cast<size_t>(y + 1) * stride + 1;
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < width_; ++x) o[x] = row[x] > t ? 255 : 0;
  }
}

double ChamferDistance::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) throw std::invalid_argument("ChamferDistance::at outside the mask");
  return static_cast<double>(d_[static_cast<size_t>(y + 1) * (width_ + 2) + static_cast<size_t>(x) + 1]) / (1 << kShift);
}

}  // namespace st::vision
