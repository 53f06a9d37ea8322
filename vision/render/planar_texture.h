// A texture lying on a plane of the room (the ceiling, z = 0), with a mip pyramid for area filtering, so
// that a renderer can sample it at any distance without aliasing.
//
// Placement follows the poster-map contract: the centre of level-0 texel (u, v) is at room
// (top_left_mm.x + u mm_per_texel, top_left_mm.y - v mm_per_texel, 0). Level L averages 2^L x 2^L level-0
// texels; its texel (i, j) is centred at level-0 coordinate 2^L i + (2^L - 1) / 2.
// Sampling is bilinear within a level and linear between the two levels bracketing the footprint
// (trilinear), with the texture's edge texels clamped.
//
// Thread-safety: immutable after construction; Sample() is const and safe from several threads.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/poster/poster_map.h"

namespace st::vision {

class PlanarTexture {
 public:
  PlanarTexture() = default;
  // image: 8-bit BGR. Throws std::invalid_argument for an empty image or a non-positive scale.
  PlanarTexture(const cv::Mat& image, const Eigen::Vector2d& top_left_mm, double mm_per_texel);
  // The poster art at its map's placement; throws when the art's size differs from the map's.
  static PlanarTexture FromPoster(const PosterMap& map, const cv::Mat& art);

  bool empty() const { return levels_.empty(); }
  // Room rectangle covered by level-0 texel centres, widened by half a texel (the printed extent).
  double min_x_mm() const { return min_x_; }
  double max_x_mm() const { return max_x_; }
  double min_y_mm() const { return min_y_; }
  double max_y_mm() const { return max_y_; }
  bool Contains(float x_mm, float y_mm) const { return x_mm >= min_x_ && x_mm <= max_x_ && y_mm >= min_y_ && y_mm <= max_y_; }

  // The colour (B, G, R, 0..255 as floats) at room (x, y) seen through a pixel whose footprint on the
  // plane spans footprint_mm.
  void Sample(float x_mm, float y_mm, float footprint_mm, float* bgr) const;
  // Faster: bilinear in the single level nearest to the footprint (no blend between levels).
  inline void SampleNearestLevel(float x_mm, float y_mm, float footprint_mm, float* bgr) const;

  double mm_per_texel() const { return mm_per_texel_; }
  int level_count() const { return static_cast<int>(levels_.size()); }

 private:
  void SampleLevel(int level, float u0, float v0, float* bgr) const {
    const cv::Mat& img = levels_[static_cast<size_t>(level)];
    const float scale = 1.0f / static_cast<float>(1 << level);
    const float offset = 0.5f * static_cast<float>((1 << level) - 1);
    float u = (u0 - offset) * scale, v = (v0 - offset) * scale;
    const float umax = static_cast<float>(img.cols - 1), vmax = static_cast<float>(img.rows - 1);
    u = u < 0.0f ? 0.0f : (u > umax ? umax : u);
    v = v < 0.0f ? 0.0f : (v > vmax ? vmax : v);
    int iu = static_cast<int>(u), iv = static_cast<int>(v);
    if (iu > img.cols - 2) iu = std::max(img.cols - 2, 0);
    if (iv > img.rows - 2) iv = std::max(img.rows - 2, 0);
    const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
    const size_t du = img.cols > 1 ? 3 : 0;
    const size_t step = img.rows > 1 ? img.step[0] : 0;
    const uchar* p = img.data + static_cast<size_t>(iv) * img.step[0] + static_cast<size_t>(iu) * 3;
    const uchar* q = p + step;
    const float w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
    bgr[0] = w00 * p[0] + w10 * p[du] + w01 * q[0] + w11 * q[du];
    bgr[1] = w00 * p[1] + w10 * p[du + 1] + w01 * q[1] + w11 * q[du + 1];
    bgr[2] = w00 * p[2] + w10 * p[du + 2] + w01 * q[2] + w11 * q[du + 2];
  }
  std::vector<cv::Mat> levels_;  // CV_8UC3, level 0 first, down to a few texels
  Eigen::Vector2d top_left_mm_ = Eigen::Vector2d::Zero();
  double mm_per_texel_ = 1.0;
  float inv_mm_per_texel_ = 1.0f;
  double min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
};

inline void PlanarTexture::SampleNearestLevel(float x_mm, float y_mm, float footprint_mm, float* bgr) const {
  const float u0 = (x_mm - static_cast<float>(top_left_mm_.x())) * inv_mm_per_texel_;
  const float v0 = (static_cast<float>(top_left_mm_.y()) - y_mm) * inv_mm_per_texel_;
  // Level = round(log2(ratio)) from the float's exponent: ratio in [2^(L-0.5), 2^(L+0.5)) -> L.
  const float ratio = footprint_mm * inv_mm_per_texel_ * 1.41421356f;
  int level = 0;
  if (ratio >= 2.0f) {
    std::uint32_t bits;
    std::memcpy(&bits, &ratio, sizeof bits);
    level = std::min(static_cast<int>((bits >> 23) & 0xff) - 127, static_cast<int>(levels_.size()) - 1);
  }
  SampleLevel(level, u0, v0, bgr);
}

}  // namespace st::vision
