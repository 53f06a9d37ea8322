#include "vision/colour/palette_match.h"

#include <algorithm>
#include <cmath>

#include "vision/poster/palette.h"

namespace st::vision {

std::array<double, 3> WhiteBalancedChromaticity(const cv::Vec3d& bgr, const cv::Vec3d& white_bgr) {
  const double r = bgr[2] / std::max(white_bgr[2], 1.0), g = bgr[1] / std::max(white_bgr[1], 1.0),
               b = bgr[0] / std::max(white_bgr[0], 1.0);
  const double sum = std::max(r + g + b, 1e-6);
  return {r / sum, g / sum, b / sum};
}

double PaletteDistance(const cv::Vec3d& observed_bgr, const cv::Vec3d& white_bgr, int palette_index) {
  const auto o = WhiteBalancedChromaticity(observed_bgr, white_bgr);
  const auto& rgb = PaletteAt(palette_index).rgb;
  const auto p = WhiteBalancedChromaticity(cv::Vec3d(rgb[2], rgb[1], rgb[0]), cv::Vec3d(255, 255, 255));
  return std::sqrt((o[0] - p[0]) * (o[0] - p[0]) + (o[1] - p[1]) * (o[1] - p[1]) + (o[2] - p[2]) * (o[2] - p[2]));
}

}  // namespace st::vision
