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

  double mm_per_texel() const { return mm_per_texel_; }
  int level_count() const { return static_cast<int>(levels_.size()); }

 private:
  void SampleLevel(int level, float u0, float v0, float* bgr) const;
  std::vector<cv::Mat> levels_;  // CV_8UC3, level 0 first, down to a few texels
  Eigen::Vector2d top_left_mm_ = Eigen::Vector2d::Zero();
  double mm_per_texel_ = 1.0;
  float inv_mm_per_texel_ = 1.0f;
  double min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
};

}  // namespace st::vision
