#include "vision/forceps/hog_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

HogField::HogField(const cv::Mat& grey, const cv::Rect& region) {
  if (grey.empty() || grey.type() != CV_8U) throw std::invalid_argument("HOG field: the image must be non-empty 8-bit grey");
  const cv::Rect r = region & cv::Rect(0, 0, grey.cols, grey.rows);
  if (r.empty()) throw std::invalid_argument("HOG field: the region does not overlap the image");
  constexpr int g = kGrid, half = kPatch / 2;
  i0_ = (r.x + g - 1) / g;
  j0_ = (r.y + g - 1) / g;
  i1_ = std::max(i0_ + 1, (r.x + r.width - 1) / g + 1);
  j1_ = std::max(j0_ + 1, (r.y + r.height - 1) / g + 1);
  // Pixels needed: patch of centre 5 i spans [5 i - 25, 5 i + 25); one more on each side for the differences.
  const int x0 = g * i0_ - half, y0 = g * j0_ - half;
  const int x1 = g * (i1_ - 1) + half, y1 = g * (j1_ - 1) + half;
  const cv::Rect want(x0 - 1, y0 - 1, x1 - x0 + 2, y1 - y0 + 2);
  cv::Mat src;
  {
    const cv::Rect inside = want & cv::Rect(0, 0, grey.cols, grey.rows);
    cv::copyMakeBorder(grey(inside), src, inside.y - want.y, want.y + want.height - inside.y - inside.height, inside.x - want.x,
                       want.x + want.width - inside.x - inside.width, cv::BORDER_REPLICATE);
  }
  cv::Mat f, gx, gy, mag, ang;
  src.convertTo(f, CV_32F);
  const cv::Mat kx = (cv::Mat_<float>(1, 3) << -1, 0, 1), ky = (cv::Mat_<float>(3, 1) << -1, 0, 1);
  cv::filter2D(f, gx, CV_32F, kx, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(f, gy, CV_32F, ky, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::cartToPolar(gx, gy, mag, ang, true);
  const int w = x1 - x0, h = y1 - y0;
  sub_cols_ = w / g;
  const int sub_rows = h / g;
  // 5x5 sub-cell histograms.
  std::vector<float> sub(static_cast<size_t>(sub_cols_) * sub_rows * kBins, 0.0f);
  energy_.assign(static_cast<size_t>(sub_cols_) * sub_rows, 0.0f);
  for (int y = 0; y < sub_rows * g; ++y) {
    const float* m = mag.ptr<float>(y + 1) + 1;
    const float* a = ang.ptr<float>(y + 1) + 1;
    for (int x = 0; x < sub_cols_ * g; ++x) {
      float deg = a[x] >= 180.0f ? a[x] - 180.0f : a[x];
      const float pos = deg / 20.0f - 0.5f;  // bin centres at 10, 30, ..., 170 degrees
      int b0 = static_cast<int>(std::floor(pos));
      const float w1 = pos - static_cast<float>(b0);
      int b1 = b0 + 1;
      if (b0 < 0) b0 += kBins;
      if (b1 >= kBins) b1 -= kBins;
      const size_t cell = static_cast<size_t>(y / g) * sub_cols_ + x / g;
      float* hist = &sub[cell * kBins];
      hist[b0] += m[x] * (1.0f - w1);
      hist[b1] += m[x] * w1;
      energy_[cell] += m[x];
    }
  }
  // Blocks: 2x2 cells of 2x2 sub-cells each, one block per sub-cell position.
  block_cols_ = sub_cols_ - 3;
  block_rows_ = sub_rows - 3;
  blocks_.assign(static_cast<size_t>(block_cols_) * block_rows_ * 36, 0.0f);
  for (int by = 0; by < block_rows_; ++by)
    for (int bx = 0; bx < block_cols_; ++bx) {
      float* out = &blocks_[(static_cast<size_t>(by) * block_cols_ + bx) * 36];
      for (int c = 0; c < 4; ++c) {
        const int cy = by + 2 * (c / 2), cx = bx + 2 * (c % 2);
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            const float* hist = &sub[(static_cast<size_t>(cy + sy) * sub_cols_ + cx + sx) * kBins];
            for (int b = 0; b < kBins; ++b) out[c * kBins + b] += hist[b];
          }
      }
      float n2 = 1e-3f;
      for (int k = 0; k < 36; ++k) n2 += out[k] * out[k];
      float inv = 1.0f / std::sqrt(n2);
      n2 = 1e-3f;
      for (int k = 0; k < 36; ++k) out[k] = std::min(0.2f, out[k] * inv), n2 += out[k] * out[k];
      inv = 1.0f / std::sqrt(n2);
      for (int k = 0; k < 36; ++k) out[k] *= inv;
    }
}

void HogField::features(int i, int j, float* out) const {
  for (int f = 0; f < kFeatures; ++f) out[f] = feature(i, j, f);
}

float HogField::energy(int i, int j) const {
  // The patch's sub-cells run from (i - i0, j - j0) over 10 x 10; the centre 6 x 6 of them.
  float s = 0;
  for (int y = 2; y < 8; ++y)
    for (int x = 2; x < 8; ++x) s += energy_[static_cast<size_t>(j - j0_ + y) * sub_cols_ + (i - i0_ + x)];
  return s / 900.0f;
}

}  // namespace st::vision
