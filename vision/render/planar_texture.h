// A texture lying on a plane of the room (the ceiling, z = 0), with a mip pyramid for area filtering, so
// that a renderer can sample it at any distance without aliasing.
//
// Placement follows the poster-map contract: the centre of level-0 texel (u, v) is at room
// (top_left_mm.x + u mm_per_texel, top_left_mm.y - v mm_per_texel, 0). Level L is level L-1 filtered (MipFilter)
// and halved; its texel (i, j) is centred at level-0 coordinate 2^L i + (2^L - 1) / 2.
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

// How each mip level is made from the one above: the six-tap binomial keeps printed edges in place
// (planar_texture.cpp); the 2 x 2 box is sharper but moves an edge by up to 0.086 of a texel with its
// phase in the texel grid, which only a texture without a regular pattern can afford.
enum class MipFilter { kBinomial, kBox };

class PlanarTexture {
 public:
  PlanarTexture() = default;
  // image: 8-bit BGR. Throws std::invalid_argument for an empty image or a non-positive scale.
  PlanarTexture(const cv::Mat& image, const Eigen::Vector2d& top_left_mm, double mm_per_texel, MipFilter filter = MipFilter::kBinomial);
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
  // Fixed-point bilinear (1/256 texel weights) straight to 8-bit BGR: the renderer's hot path.
  inline void SampleAtLevelU8(float x_mm, float y_mm, int level, uchar* bgr) const;
  // The same in two steps, for loops that compute levels in bulk.
  inline int LevelFor(float footprint_mm) const;
  // The same from the squared footprint (no square root in the caller's loop).
  inline int LevelForSquared(float footprint2_mm2) const;
  inline void SampleAtLevel(float x_mm, float y_mm, int level, float* bgr) const;

  double mm_per_texel() const { return mm_per_texel_; }
  int level_count() const { return static_cast<int>(levels_.size()); }
  const Eigen::Vector2d& top_left_mm() const { return top_left_mm_; }
  float inv_mm_per_texel() const { return inv_mm_per_texel_; }

  // The levels as one buffer, laid out for samplers that gather texels by 32-bit byte offsets: texel
  // (u, v) of level L starts at data + base[L] + v step[L] + 3 u, and at least 4 bytes are readable from
  // any texel. Fields as in the scalar path (LevelView), one entry per level.
  static constexpr int kMaxLevels = 24;
  struct LevelTables {
    const uchar* data = nullptr;
    int levels = 0;
    bool gatherable = false;  // every offset fits a 32-bit int
    float scale[kMaxLevels], offset[kMaxLevels], umax[kMaxLevels], vmax[kMaxLevels];
    int base[kMaxLevels], step[kMaxLevels], du[kMaxLevels], dv[kMaxLevels], iumax[kMaxLevels], ivmax[kMaxLevels];
  };
  const LevelTables& tables() const { return tables_; }

 private:
  // What sampling needs of a level, flattened so the hot loop touches one small struct.
  struct LevelView {
    const uchar* data;
    size_t step, du, dv;  // row stride; next texel across (3 or 0) and down (step or 0) for 1-texel levels
    float scale, offset, umax, vmax;
    int iumax, ivmax;  // largest top-left texel of a bilinear quad
  };
  void SampleLevel(int level, float u0, float v0, float* bgr) const {
    const LevelView& L = views_[static_cast<size_t>(level)];
    float u = (u0 - L.offset) * L.scale, v = (v0 - L.offset) * L.scale;
    u = u < 0.0f ? 0.0f : (u > L.umax ? L.umax : u);
    v = v < 0.0f ? 0.0f : (v > L.vmax ? L.vmax : v);
    int iu = static_cast<int>(u), iv = static_cast<int>(v);
    iu = iu > L.iumax ? L.iumax : iu;
    iv = iv > L.ivmax ? L.ivmax : iv;
    const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
    const uchar* p = L.data + static_cast<size_t>(iv) * L.step + static_cast<size_t>(iu) * 3;
    const uchar* q = p + L.dv;
    const size_t du = L.du;
    const float w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
    bgr[0] = w00 * p[0] + w10 * p[du] + w01 * q[0] + w11 * q[du];
    bgr[1] = w00 * p[1] + w10 * p[du + 1] + w01 * q[1] + w11 * q[du + 1];
    bgr[2] = w00 * p[2] + w10 * p[du + 2] + w01 * q[2] + w11 * q[du + 2];
  }
  cv::Mat buffer_;  // owns every level's texels, with a padding texel at the end
  std::vector<cv::Mat> levels_;  // headers into buffer_
  LevelTables tables_;
  std::vector<LevelView> views_;  // CV_8UC3, level 0 first, down to a few texels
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

inline void PlanarTexture::SampleAtLevelU8(float x_mm, float y_mm, int level, uchar* bgr) const {
  const LevelView& L = views_[static_cast<size_t>(level)];
  float u = ((x_mm - static_cast<float>(top_left_mm_.x())) * inv_mm_per_texel_ - L.offset) * L.scale;
  float v = ((static_cast<float>(top_left_mm_.y()) - y_mm) * inv_mm_per_texel_ - L.offset) * L.scale;
  u = u < 0.0f ? 0.0f : (u > L.umax ? L.umax : u);
  v = v < 0.0f ? 0.0f : (v > L.vmax ? L.vmax : v);
  const int fu_all = static_cast<int>(u * 256.0f), fv_all = static_cast<int>(v * 256.0f);
  int iu = fu_all >> 8, iv = fv_all >> 8;
  int fu = fu_all & 255, fv = fv_all & 255;
  if (iu > L.iumax) { fu += (iu - L.iumax) << 8; iu = L.iumax; }
  if (iv > L.ivmax) { fv += (iv - L.ivmax) << 8; iv = L.ivmax; }
  const uchar* p = L.data + static_cast<size_t>(iv) * L.step + static_cast<size_t>(iu) * 3;
  const uchar* q = p + L.dv;
  const size_t du = L.du;
  const unsigned w00 = static_cast<unsigned>((256 - fu) * (256 - fv)), w10 = static_cast<unsigned>(fu * (256 - fv));
  const unsigned w01 = static_cast<unsigned>((256 - fu) * fv), w11 = static_cast<unsigned>(fu * fv);
  for (int c = 0; c < 3; ++c)
    bgr[c] = static_cast<uchar>((w00 * p[c] + w10 * p[du + c] + w01 * q[c] + w11 * q[du + c] + 32768u) >> 16);
}

inline int PlanarTexture::LevelFor(float footprint_mm) const {
  const float ratio = footprint_mm * inv_mm_per_texel_ * 1.41421356f;
  if (ratio < 2.0f) return 0;
  std::uint32_t bits;
  std::memcpy(&bits, &ratio, sizeof bits);
  const int level = static_cast<int>((bits >> 23) & 0xff) - 127;
  return level < static_cast<int>(views_.size()) - 1 ? level : static_cast<int>(views_.size()) - 1;
}

inline int PlanarTexture::LevelForSquared(float footprint2_mm2) const {
  // round(log2(ratio)) = floor(log2(2 ratio^2) / 2), read from the float exponent of 2 ratio^2.
  const float r2 = footprint2_mm2 * inv_mm_per_texel_ * inv_mm_per_texel_ * 2.0f;
  if (r2 < 4.0f) return 0;
  std::uint32_t bits;
  std::memcpy(&bits, &r2, sizeof bits);
  const int level = (static_cast<int>((bits >> 23) & 0xff) - 127) >> 1;
  return level < static_cast<int>(views_.size()) - 1 ? level : static_cast<int>(views_.size()) - 1;
}

inline void PlanarTexture::SampleAtLevel(float x_mm, float y_mm, int level, float* bgr) const {
  SampleLevel(level, (x_mm - static_cast<float>(top_left_mm_.x())) * inv_mm_per_texel_, (static_cast<float>(top_left_mm_.y()) - y_mm) * inv_mm_per_texel_, bgr);
}

}  // namespace st::vision
