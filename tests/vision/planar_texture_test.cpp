// The mip levels of a planar texture must not move printed edges. A poster's crosses sit on a regular
// pitch, so an edge shift that depends on where the edge falls in a level's texel grid does not average
// out: it warps the printed geometry the same way in every frame, and the trocar pose and the pivot fit
// inherit it as a bias. The requirement behind the bound: the pivot within 1 mm needs the pose's tilt bias
// well under 0.01 degree per unit of tilt, which the 2 x 2 box pyramid (0.086 texel) missed by five times.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "vision/render/planar_texture.h"

using namespace st::vision;

namespace {

// Where the grey level read along +x (or +y) at level `level` crosses half way from dark to white, mm.
double ReadEdge(const PlanarTexture& texture, int level, bool along_x, double from_mm, double to_mm) {
  double previous = 0, previous_s = from_mm;
  for (double s = from_mm; s <= to_mm; s += 0.01) {
    float bgr[3];
    if (along_x) texture.SampleAtLevel(static_cast<float>(s), 0.0f, level, bgr);
    else texture.SampleAtLevel(0.0f, static_cast<float>(s), level, bgr);
    const double grey = (bgr[0] + bgr[1] + bgr[2]) / 3.0;
    if (s > from_mm && previous < 127.5 && grey >= 127.5) return previous_s + (127.5 - previous) / (grey - previous) * (s - previous_s);
    previous = grey;
    previous_s = s;
  }
  return std::nan("");
}

}  // namespace

TEST_CASE("mip levels keep a printed edge where it is, wherever it falls in the texel grid", "[vision][render]") {
  // 1 texel = 1 mm at level 0; a 512 x 512 texture dark left of (below) the edge and white beyond, the
  // edge anti-aliased by its coverage of the texel it crosses, as the poster art is.
  constexpr int kSize = 512;
  constexpr double kMmPerTexel = 1.0;
  auto worst_shift = [&](MipFilter filter, bool along_x) {
    double worst_texels = 0;
    for (int step = 0; step < 16; ++step) {
      const double edge_mm = 0.37 + step / 16.0;  // room coordinate of the edge, phases over a level-4 texel
      cv::Mat image(kSize, kSize, CV_8UC3);
      const Eigen::Vector2d top_left(-kSize / 2 * kMmPerTexel, kSize / 2 * kMmPerTexel);
      for (int v = 0; v < kSize; ++v)
        for (int u = 0; u < kSize; ++u) {
          // Texel (u, v) covers room [x - 0.5, x + 0.5] around its centre x = top_left.x + u (y likewise).
          const double centre = along_x ? top_left.x() + u : top_left.y() - v;
          const double white = std::clamp(centre + 0.5 - edge_mm, 0.0, 1.0);
          const auto grey = static_cast<uchar>(std::lround(255.0 * white));
          image.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
        }
      const PlanarTexture texture(image, top_left, kMmPerTexel, filter);
      for (int level = 1; level <= 4; ++level) {  // level 0 is the art's own anti-aliasing
        const double read = ReadEdge(texture, level, along_x, edge_mm - 40, edge_mm + 40);
        REQUIRE(std::isfinite(read));
        worst_texels = std::max(worst_texels, std::abs(read - edge_mm) / std::ldexp(kMmPerTexel, level));
      }
    }
    return worst_texels;
  };
  for (const bool along_x : {true, false}) {
    const double binomial = worst_shift(MipFilter::kBinomial, along_x), box = worst_shift(MipFilter::kBox, along_x);
    INFO((along_x ? "x" : "y") << ": worst edge shift " << binomial << " of a texel of its level (box pyramid " << box << ")");
    CHECK(binomial <= 0.04);
    CHECK(box > 0.06);  // the reason for the binomial: the box moves edges by twice as much
  }
}
