#include "vision/endoscope/stereo_pair_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

// 1 tissue, 0 grey, -1 outside the image.
int IsTissue(const cv::Mat& bgr, const Eigen::Vector2d& p, const ShaftPairCheckOptions& o) {
  const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
  if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) return -1;
  const cv::Vec3b v = bgr.at<cv::Vec3b>(y, x);
  if (std::max({v[0], v[1], v[2]}) >= o.clipped_level) return 0;
  const double grey = (v[0] + v[1] + v[2]) / 3.0;
  const double c = std::sqrt((v[0] - grey) * (v[0] - grey) + (v[1] - grey) * (v[1] - grey) + (v[2] - grey) * (v[2] - grey));
  return c >= o.min_tissue_chroma * (grey + o.dark_level) ? 1 : 0;
}

}  // namespace

std::string ShaftPairCheckOptions::Check() const {
  if (!(min_tissue_chroma > 0)) return "min_tissue_chroma must be positive";
  if (!(dark_level > 0)) return "dark_level must be positive";
  if (!(clipped_level > 0 && clipped_level <= 255)) return "clipped_level must be in (0, 255]";
  if (!(outside_widths > 0)) return "outside_widths must be positive";
  if (!(min_inside_grey >= 0 && min_inside_grey <= 1)) return "min_inside_grey must be in [0, 1]";
  if (!(min_outside_tissue >= 0 && min_outside_tissue <= 1)) return "min_outside_tissue must be in [0, 1]";
  if (samples < 4) return "samples must be at least 4";
  return "";
}

bool PairBoundsShaft(const cv::Mat& bgr, const ShaftPair& p, const ShaftPairCheckOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("ShaftPairCheckOptions: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("PairBoundsShaft needs an 8-bit BGR image");
  const Eigen::Vector2d dir = (p.borders[0].dir + p.borders[1].dir).normalized();
  // The overlap of both segments along the axis, from the tip-side endpoints.
  const Eigen::Vector2d origin = 0.5 * (p.tip_end_px[0] + p.tip_end_px[1]);
  const double len = std::min((p.handle_end_px[0] - p.tip_end_px[0]).dot(dir), (p.handle_end_px[1] - p.tip_end_px[1]).dot(dir));
  if (!(len > 0)) return false;
  const double offset = std::max(2.0, o.outside_widths * p.separation_px);
  int inside = 0, inside_n = 0, outside[2] = {0, 0}, outside_n[2] = {0, 0};
  for (int i = 0; i < o.samples; ++i) {
    const Eigen::Vector2d c = origin + (len * (i + 0.5) / o.samples) * dir;
    Eigen::Vector2d foot[2];
    for (int k = 0; k < 2; ++k) {
      const ImageLine& b = p.borders[static_cast<size_t>(k)];
      foot[k] = b.point_px + (c - b.point_px).dot(b.dir) * b.dir;
    }
    const Eigen::Vector2d mid = 0.5 * (foot[0] + foot[1]);
    for (double t : {-0.25, 0.0, 0.25}) {
      const int s = IsTissue(bgr, mid + t * (foot[1] - foot[0]), o);
      if (s < 0) continue;
      ++inside_n;
      inside += s == 0;
    }
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d out = (foot[k] - mid).normalized();
      const int s = IsTissue(bgr, foot[k] + offset * out, o);
      if (s < 0) continue;
      ++outside_n[k];
      outside[k] += s;
    }
  }
  if (inside_n == 0 || outside_n[0] == 0 || outside_n[1] == 0) return false;
  return inside >= o.min_inside_grey * inside_n && outside[0] >= o.min_outside_tissue * outside_n[0] &&
         outside[1] >= o.min_outside_tissue * outside_n[1];
}

}  // namespace st::vision
