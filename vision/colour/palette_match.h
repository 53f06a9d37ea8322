// How well an observed colour matches a palette colour once the scene's illumination is divided out.
// The reference white seen next to the colour (the poster's paper, a marker's white) gives the per-channel
// gain of the light and the camera (von Kries adaptation), so a colour temperature or exposure change
// scales both alike and cancels. What remains is compared as chromaticity, which also discards shading.
// Thread-safety: free functions on values.
#pragma once
#include <array>
#include <opencv2/core.hpp>

namespace st::vision {

// Chromaticity (r, g, b summing to 1) of a BGR colour after dividing by the white's BGR.
std::array<double, 3> WhiteBalancedChromaticity(const cv::Vec3d& bgr, const cv::Vec3d& white_bgr);

// Euclidean distance between the balanced chromaticity of an observation and that of palette colour
// `index` printed on white paper. 0 for a perfect match; the closest two palette colours (blue and
// cyan) are 0.26 apart, red and yellow 0.39, all others further.
double PaletteDistance(const cv::Vec3d& observed_bgr, const cv::Vec3d& white_bgr, int palette_index);

}  // namespace st::vision
