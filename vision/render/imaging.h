// What a cheap camera does to the light before a frame reaches the detector: lens blur, motion blur,
// vignetting, exposure gain, the illuminant's colour temperature against a fixed white balance, sensor
// noise and JPEG compression. Applied in that physical order by ApplyImaging.
// Thread-safety: free functions; the noise table is built once (thread-safe static) and only read.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct ImagingOptions {
  double gain = 1.0;                // exposure gain, 1 = nominal; the standard conditions use 0.6-1.2
  double colour_temperature_k = 6500.0;  // illuminant, K; the camera's white balance is fixed at 6500 K
  double vignetting = 0.25;         // relative light loss at the image corners (cos^4-like falloff)
  double blur_sigma_px = 0.0;       // Gaussian lens blur, px (standard conditions: 0.7)
  Eigen::Vector2d motion_blur_px = Eigen::Vector2d::Zero();  // image motion during the exposure, px
  double noise_sigma = 0.0;         // additive Gaussian sensor noise, grey levels (standard: 3)
  int jpeg_quality = 0;             // 1..100 for a JPEG round trip, 0 for none (standard: 85)
  std::uint64_t noise_seed = 1;     // noise pattern; the same seed gives the same frame
  std::string Check() const;
};

// sRGB channel multipliers (B, G, R) of an illuminant at kelvin seen through a 6500 K white balance.
cv::Vec3f IlluminantGainsBgr(double kelvin);

// In place on an 8-bit BGR image. vignette_profile: CV_32F of the image size from MakeVignetteProfile
// (the light at a pixel is scaled by 1 - options.vignetting * profile), or empty for none.
void ApplyImaging(cv::Mat& bgr, const ImagingOptions& options, const cv::Mat& vignette_profile);

// 0 at the image centre rising smoothly to 1 at the corners: q (0.7 + 0.3 q), q = (r / r_corner)^2, close
// to the cos^4 law of a short lens.
cv::Mat MakeVignetteProfile(int width, int height);

}  // namespace st::vision
