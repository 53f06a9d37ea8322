#include "vision/tissue/stereo_disparity.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

namespace st::vision {

std::string StereoDisparityOptions::Check() const {
  if (num_disparities < 16 || num_disparities % 16 != 0) return "num_disparities must be a positive multiple of 16";
  if (min_disparity < -256 || min_disparity > 256) return "min_disparity must be in [-256, 256]";
  if (block_size < 3 || block_size > 21 || block_size % 2 == 0) return "block_size must be odd in [3, 21]";
  if (p1_factor < 1 || p2_factor <= p1_factor) return "p1_factor must be >= 1 and p2_factor > p1_factor";
  if (uniqueness_ratio < 0 || uniqueness_ratio > 50) return "uniqueness_ratio must be in [0, 50]";
  if (speckle_window < 0 || speckle_range < 0) return "speckle_window and speckle_range must be >= 0";
  if (!(wls_lambda > 0) || !(wls_sigma_color > 0)) return "wls_lambda and wls_sigma_color must be > 0";
  if (!std::isfinite(offset_px)) return "offset_px must be finite";
  if (!(min_confidence >= 0 && min_confidence <= 255)) return "min_confidence must be in [0, 255]";
  if (auto e = refinement.Check(); !e.empty()) return "refinement: " + e;
  return "";
}

StereoDisparity::StereoDisparity(StereoDisparityOptions options) : options_(options) {
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("stereo disparity options: " + e);
}

cv::Mat StereoDisparity::Compute(const cv::Mat& left, const cv::Mat& right, const cv::Rect& region) const {
  if (left.empty() || left.size() != right.size() || left.type() != right.type() || (left.type() != CV_8U && left.type() != CV_8UC3))
    throw std::invalid_argument("stereo disparity: two 8-bit grey or BGR images of one size expected");
  const StereoDisparityOptions& o = options_;
  cv::Mat out(left.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const cv::Rect bounds(0, 0, left.cols, left.rows);
  const cv::Rect want = region & bounds;
  if (want.area() == 0) return out;
  // The crop: the region, the search range to its left, and a block's margin all round (the matcher's
  // aggregation and the WLS filter need context at the borders).
  const int margin = o.block_size + 8;
  const int reach = o.min_disparity + o.num_disparities;
  const cv::Rect crop = cv::Rect(want.x - reach - margin, want.y - margin, want.width + reach + 2 * margin, want.height + 2 * margin) & bounds;
  const cv::Mat l = left(crop), r = right(crop);
  const int channels = left.channels();
  const int area = o.block_size * o.block_size;
  cv::Ptr<cv::StereoSGBM> matcher = cv::StereoSGBM::create(o.min_disparity, o.num_disparities, o.block_size, o.p1_factor * channels * area,
                                                           o.p2_factor * channels * area, o.disp12_max_diff, 63, o.uniqueness_ratio,
                                                           o.speckle_window, o.speckle_range, o.eight_paths ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM);
  cv::Mat disp16, filtered16, confidence;
  matcher->compute(l, r, disp16);
  if (o.wls) {
    cv::Ptr<cv::StereoMatcher> right_matcher = cv::ximgproc::createRightMatcher(matcher);
    cv::Mat right16;
    right_matcher->compute(r, l, right16);
    cv::Ptr<cv::ximgproc::DisparityWLSFilter> wls = cv::ximgproc::createDisparityWLSFilter(matcher);
    wls->setLambda(o.wls_lambda);
    wls->setSigmaColor(o.wls_sigma_color);
    wls->filter(disp16, l, filtered16, right16, cv::Rect(), r);
    confidence = wls->getConfidenceMap();
  } else {
    filtered16 = disp16;
  }
  // The factor 16, once: CV_16S fixed point with 4 fractional bits. Matcher-invalid pixels carry
  // (min_disparity - 1) x 16.
  const int invalid16 = (o.min_disparity - 1) * 16;
  for (int v = want.y; v < want.y + want.height; ++v) {
    const short* d = filtered16.ptr<short>(v - crop.y);
    const float* c = confidence.empty() ? nullptr : confidence.ptr<float>(v - crop.y);
    float* dst = out.ptr<float>(v);
    for (int u = want.x; u < want.x + want.width; ++u) {
      const int uc = u - crop.x;
      if (uc < reach || d[uc] <= invalid16 || (c && c[uc] < o.min_confidence)) continue;
      dst[u] = static_cast<float>(d[uc] / 16.0);
    }
  }
  if (o.refine) out = RefineDisparity(left, right, out, want, o.refinement);
  if (o.offset_px != 0) out += o.offset_px;  // NaN stays NaN
  return out;
}

}  // namespace st::vision
