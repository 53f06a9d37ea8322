#include "vision/tissue/subpixel_refinement.h"

#include <cmath>
#include <limits>
#include <optional>
#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

cv::Mat GreyFloat(const cv::Mat& image) {
  cv::Mat grey, out;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  grey.convertTo(out, CV_32F);
  return out;
}

// Catmull-Rom cubic interpolation of row[] at x (clamped to the row).
inline double SampleRow(const float* row, int cols, double x) {
  const int i = static_cast<int>(std::floor(x));
  const double t = x - i;
  auto at = [&](int k) { return static_cast<double>(row[k < 0 ? 0 : (k >= cols ? cols - 1 : k)]); };
  const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
  const double a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3;
  const double b = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
  const double c = -0.5 * p0 + 0.5 * p2;
  return ((a * t + b) * t + c) * t + p1;
}

// The refined disparity of the window of half-size h about (u, row) of the band's grey images, from d0;
// nullopt when rejected.
std::optional<double> RefineAt(const cv::Mat& l, const cv::Mat& r, int row, int u, double d0, int h, const SubpixelRefinementOptions& o,
                               std::vector<double>& values) {
  const int n = (2 * h + 1) * (2 * h + 1);
  const double min_sum_j2 = o.min_gradient * o.min_gradient * n;
  values.resize(static_cast<size_t>(n));
  // The left window's mean and gradient, once: J is the template's (inverse-compositional style), so
  // it carries none of the right image's noise at the sampled point (which would correlate with the
  // residual and pull the estimate towards the samples).
  double mean_l = 0, mean_j = 0;
  for (int dy = -h; dy <= h; ++dy) {
    const float* lr = l.ptr<float>(row + dy);
    for (int dx = -h; dx <= h; ++dx) {
      mean_l += lr[u + dx];
      mean_j += 0.5 * (lr[u + dx + 1] - lr[u + dx - 1]);
    }
  }
  mean_l /= n;
  mean_j /= n;
  double jj = 0;
  for (int dy = -h; dy <= h; ++dy) {
    const float* lr = l.ptr<float>(row + dy);
    for (int dx = -h; dx <= h; ++dx) {
      const double j = 0.5 * (lr[u + dx + 1] - lr[u + dx - 1]) - mean_j;
      jj += j * j;
    }
  }
  if (jj < min_sum_j2) return std::nullopt;
  double d = d0;
  bool ok = false;
  for (int it = 0; it < o.iterations; ++it) {
    double mean_r = 0;
    int k = 0;
    for (int dy = -h; dy <= h; ++dy) {
      const float* rr = r.ptr<float>(row + dy);
      for (int dx = -h; dx <= h; ++dx, ++k) {
        values[static_cast<size_t>(k)] = SampleRow(rr, r.cols, u + dx - d);
        mean_r += values[static_cast<size_t>(k)];
      }
    }
    mean_r /= n;
    double jr = 0;
    k = 0;
    for (int dy = -h; dy <= h; ++dy) {
      const float* lr = l.ptr<float>(row + dy);
      for (int dx = -h; dx <= h; ++dx, ++k) {
        const double j = 0.5 * (lr[u + dx + 1] - lr[u + dx - 1]) - mean_j;
        jr += j * ((values[static_cast<size_t>(k)] - mean_r) - (lr[u + dx] - mean_l));
      }
    }
    // r(d + s) ~ r(d) - J s (R is sampled at x - d, and R(x - d) ~ L(x) there): s = sum(J r) / sum(J J).
    const double step = jr / jj;
    d += step;
    if (std::abs(d - d0) > o.max_step_px) break;
    if (std::abs(step) < o.converged_px) {
      ok = true;
      break;
    }
  }
  if (!ok) return std::nullopt;
  return d;
}

}  // namespace

std::string SubpixelRefinementOptions::Check() const {
  if (half_window_px < 1 || half_window_px > 15) return "half_window_px must be in [1, 15]";
  if (iterations < 1 || iterations > 50) return "iterations must be in [1, 50]";
  if (!(converged_px > 0 && converged_px < 1)) return "converged_px must be in (0, 1)";
  if (!(max_step_px > 0 && max_step_px <= 5)) return "max_step_px must be in (0, 5]";
  if (!(min_gradient >= 0)) return "min_gradient must be >= 0";
  if (fallback_half_window_px < 0 || fallback_half_window_px > 15) return "fallback_half_window_px must be in [0, 15]";
  return "";
}

cv::Mat RefineDisparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& disparity_px, const cv::Rect& region,
                        const SubpixelRefinementOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("sub-pixel refinement options: " + e);
  if (left.empty() || left.size() != right.size() || left.type() != right.type() || (left.type() != CV_8U && left.type() != CV_8UC3))
    throw std::invalid_argument("sub-pixel refinement: two 8-bit grey or BGR images of one size expected");
  if (disparity_px.type() != CV_32F || disparity_px.size() != left.size())
    throw std::invalid_argument("sub-pixel refinement: a CV_32F disparity of the images' size expected");
  cv::Mat out = disparity_px.clone();
  const int h = o.half_window_px, reach = std::max(h, o.fallback_half_window_px);
  const cv::Rect inner(reach + 1, reach, left.cols - 2 * reach - 2, left.rows - 2 * reach);  // +1: the template's central differences
  const cv::Rect want = region & inner;
  if (want.area() <= 0) return out;
  // Only the rows the windows touch, and all columns (the right partners lie to the left).
  const cv::Rect band(0, want.y - reach, left.cols, want.height + 2 * reach);
  const cv::Mat l = GreyFloat(left(band)), r = GreyFloat(right(band));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<double> values;
  for (int v = want.y; v < want.y + want.height; ++v) {
    float* dst = out.ptr<float>(v);
    for (int u = want.x; u < want.x + want.width; ++u) {
      const double d0 = dst[u];
      if (!std::isfinite(d0)) continue;
      auto d = RefineAt(l, r, v - band.y, u, d0, h, o, values);
      // Weak texture: a larger window may hold enough (an adaptive window, as Kanade & Okutomi's).
      if (!d && o.fallback_half_window_px > h) d = RefineAt(l, r, v - band.y, u, d0, o.fallback_half_window_px, o, values);
      dst[u] = d ? static_cast<float>(*d) : nan;
    }
  }
  return out;
}

}  // namespace st::vision
