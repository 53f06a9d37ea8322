#include "vision/render/ceiling_scene.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string CeilingClutterOptions::Check() const {
  if (!(extent_mm >= 1000 && extent_mm <= 30000)) return "extent_mm must be in [1000, 30000]";
  if (!(mm_per_texel >= 0.5 && mm_per_texel <= 50)) return "mm_per_texel must be in [0.5, 50]";
  if (!(tile_mm > 50)) return "tile_mm must exceed 50";
  if (lamps < 0 || vents < 0) return "lamps and vents must not be negative";
  return "";
}

CeilingScene::CeilingScene(const PosterMap& map, const cv::Mat& art, const CeilingClutterOptions& options)
    : poster_(PlanarTexture::FromPoster(map, art)), map_(map), has_map_(true) {
  BuildCeiling(options);
}

CeilingScene::CeilingScene(PlanarTexture texture, const CeilingClutterOptions& options) : poster_(std::move(texture)) {
  BuildCeiling(options);
}

void CeilingScene::BuildCeiling(const CeilingClutterOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("ceiling clutter: " + e);
  const int n = static_cast<int>(std::lround(o.extent_mm / o.mm_per_texel));
  const double s = o.mm_per_texel, half = 0.5 * o.extent_mm;
  const Eigen::Vector2d top_left(-half + 0.5 * s, half - 0.5 * s);
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(226, 230, 232));  // off-white acoustic tiles, slightly warm
  auto to_px = [&](double x, double y) { return cv::Point2d((x - top_left.x()) / s, (top_left.y() - y) / s); };
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  // Keep clutter off the poster and a margin around it.
  const double pad = 150.0;
  auto overlaps_poster = [&](double x0, double y0, double x1, double y1) {
    return !(x1 < poster_.min_x_mm() - pad || x0 > poster_.max_x_mm() + pad || y1 < poster_.min_y_mm() - pad || y0 > poster_.max_y_mm() + pad);
  };
  if (o.clutter) {
    // Tile texture: faint per-tile shade and speckle, then the T-bar grid.
    cv::Mat speckle(n, n, CV_8UC1);
    cv::randu(speckle, 0, 14);
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    for (auto& c : ch) cv::subtract(c, speckle, c);
    cv::merge(ch, img);
    const double offset = uni(rng) * o.tile_mm;
    for (double g = -half + offset; g < half; g += o.tile_mm) {
      cv::line(img, to_px(g, -half), to_px(g, half), cv::Scalar(175, 180, 184), std::max(1, static_cast<int>(std::lround(18.0 / s))), cv::LINE_AA);
      cv::line(img, to_px(-half, g), to_px(half, g), cv::Scalar(175, 180, 184), std::max(1, static_cast<int>(std::lround(18.0 / s))), cv::LINE_AA);
    }
    auto place = [&](double w, double h, double* x0, double* y0) {
      for (int tries = 0; tries < 200; ++tries) {
        *x0 = (uni(rng) - 0.5) * (o.extent_mm - w - 200);
        *y0 = (uni(rng) - 0.5) * (o.extent_mm - h - 200);
        if (!overlaps_poster(*x0, *y0, *x0 + w, *y0 + h) && std::hypot(*x0, *y0) < 2600) return true;
      }
      return false;
    };
    for (int i = 0; i < o.lamps; ++i) {
      const bool tall = uni(rng) < 0.5;
      const double w = tall ? 600 : 1200, h = tall ? 1200 : 600;
      double x0, y0;
      if (!place(w, h, &x0, &y0)) continue;
      cv::rectangle(img, to_px(x0, y0 + h), to_px(x0 + w, y0), cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
      cv::rectangle(img, to_px(x0 + 30, y0 + h - 30), to_px(x0 + w - 30, y0 + 30), cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
      // Diffuser louvres: thin darker bars across the light.
      for (double b = 120; b < std::max(w, h) - 60; b += 120) {
        if (tall) cv::line(img, to_px(x0 + 30, y0 + b), to_px(x0 + w - 30, y0 + b), cv::Scalar(215, 215, 215), 2, cv::LINE_AA);
        else cv::line(img, to_px(x0 + b, y0 + 30), to_px(x0 + b, y0 + h - 30), cv::Scalar(215, 215, 215), 2, cv::LINE_AA);
      }
    }
    for (int i = 0; i < o.vents; ++i) {
      const double w = 400 + 200 * uni(rng), h = w;
      double x0, y0;
      if (!place(w, h, &x0, &y0)) continue;
      cv::rectangle(img, to_px(x0, y0 + h), to_px(x0 + w, y0), cv::Scalar(140, 142, 145), cv::FILLED, cv::LINE_AA);
      for (double b = 40; b < w - 30; b += 40)
        cv::rectangle(img, to_px(x0 + 25, y0 + b + 12), to_px(x0 + w - 25, y0 + b), cv::Scalar(70, 72, 75), cv::FILLED, cv::LINE_AA);
    }
  }
  // The poster sheet itself is white paper on the ceiling; the renderer samples the poster texture there.
  cv::rectangle(img, to_px(poster_.min_x_mm(), poster_.max_y_mm()), to_px(poster_.max_x_mm(), poster_.min_y_mm()), cv::Scalar(250, 250, 250),
                cv::FILLED, cv::LINE_AA);
  ceiling_ = PlanarTexture(img, top_left, s);
}

}  // namespace st::vision
