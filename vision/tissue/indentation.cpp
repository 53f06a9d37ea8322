#include "vision/tissue/indentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string IndentationOptions::Check() const {
  if (!(inner_fraction > 0.05 && inner_fraction < 1)) return "inner_fraction must be in (0.05, 1)";
  if (!(ring_from > inner_fraction && ring_from < 1)) return "ring_from must be in (inner_fraction, 1)";
  if (!(percentile >= 50 && percentile <= 100)) return "percentile must be in [50, 100]";
  if (median_px < 1 || median_px % 2 == 0 || median_px > 5) return "median_px must be 1, 3 or 5";
  if (!(threshold_mm > 0)) return "threshold_mm must be > 0";
  if (!(noise_k >= 0)) return "noise_k must be >= 0";
  if (min_pixels < 1) return "min_pixels must be >= 1";
  return "";
}

Indentation MeasureIndentation(const TipDepthMap& reference, const TipDepthMap& current, const IndentationOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("indentation options: " + e);
  if (reference.depth_mm.empty() || reference.depth_mm.size() != current.depth_mm.size() || reference.depth_mm.type() != CV_32F ||
      current.depth_mm.type() != CV_32F)
    throw std::invalid_argument("indentation: two CV_32F depth maps of one size expected");
  Indentation out;
  const cv::Rect roi = reference.region;
  cv::Mat dz = current.depth_mm(roi) - reference.depth_mm(roi);  // NaN where either is NaN
  const cv::Mat valid = dz == dz;                                   // NaN compares unequal
  dz.setTo(0, ~valid);
  if (o.median_px > 1) cv::medianBlur(dz, dz, o.median_px);
  std::vector<float> inner, ring;
  const double r = reference.radius_px;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      if (!valid.at<uchar>(v, u)) continue;
      const double rho = std::hypot(roi.x + u - reference.centre_px.x(), roi.y + v - reference.centre_px.y()) / r;
      if (rho <= o.inner_fraction) inner.push_back(dz.at<float>(v, u));
      else if (rho >= o.ring_from && rho <= 1.0) ring.push_back(dz.at<float>(v, u));
    }
  out.inner_pixels = static_cast<int>(inner.size());
  out.ring_pixels = static_cast<int>(ring.size());
  if (out.inner_pixels < o.min_pixels || out.ring_pixels < o.min_pixels) return out;
  std::nth_element(ring.begin(), ring.begin() + static_cast<long>(ring.size() / 2), ring.end());
  out.baseline_mm = ring[ring.size() / 2];
  std::vector<float> deviation(ring.size());
  for (size_t i = 0; i < ring.size(); ++i) deviation[i] = std::abs(ring[i] - static_cast<float>(out.baseline_mm));
  std::nth_element(deviation.begin(), deviation.begin() + static_cast<long>(deviation.size() / 2), deviation.end());
  out.noise_mm = 1.4826 * deviation[deviation.size() / 2];
  out.threshold_mm = std::max(o.threshold_mm, o.noise_k * out.noise_mm);
  const size_t k = std::min(inner.size() - 1, static_cast<size_t>(o.percentile / 100.0 * (inner.size() - 1) + 0.5));
  std::nth_element(inner.begin(), inner.begin() + static_cast<long>(k), inner.end());
  out.measured = true;
  out.indentation_mm = inner[k] - out.baseline_mm;
  out.detected = out.indentation_mm >= out.threshold_mm;
  return out;
}

}  // namespace st::vision
