#include "vision/endoscope/frangi.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string FrangiOptions::Check() const {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) return "sigma must be a positive number of pixels";
  if (!(beta > 0.0) || !std::isfinite(beta)) return "beta must be positive";
  if (!(c_fraction > 0.0) || !std::isfinite(c_fraction)) return "c_fraction must be positive";
  return "";
}

Hessian ComputeHessian(const cv::Mat& grey, double sigma) {
  if (grey.empty() || grey.channels() != 1) throw std::invalid_argument("ComputeHessian needs a single-channel image");
  if (!(sigma > 0.0)) throw std::invalid_argument("ComputeHessian: sigma must be positive");
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  cv::Mat smooth;
  cv::GaussianBlur(f, smooth, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  // Second differences of the smoothed image; the Gaussian already provides the regularisation.
  const float s2 = static_cast<float>(sigma * sigma);
  const cv::Mat kxx = (cv::Mat_<float>(1, 3) << s2, -2 * s2, s2);
  const cv::Mat kx = (cv::Mat_<float>(1, 3) << -0.5f, 0.f, 0.5f);
  const cv::Mat ky = (cv::Mat_<float>(3, 1) << -0.5f * s2, 0.f, 0.5f * s2);
  const cv::Mat one = (cv::Mat_<float>(1, 1) << 1.f);
  Hessian h;
  cv::sepFilter2D(smooth, h.xx, CV_32F, kxx, one, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::sepFilter2D(smooth, h.yy, CV_32F, one, kxx.t(), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::sepFilter2D(smooth, h.xy, CV_32F, kx, ky, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return h;
}

cv::Mat FrangiResponse(const Hessian& hessian, const FrangiOptions& options, cv::Rect roi) {
  if (const std::string err = options.Check(); !err.empty()) throw std::invalid_argument("FrangiOptions: " + err);
  const cv::Rect full(0, 0, hessian.xx.cols, hessian.xx.rows);
  roi = roi.area() == 0 ? full : (roi & full);
  cv::Mat out = cv::Mat::zeros(full.size(), CV_32F);
  if (roi.area() == 0) return out;
  // Eigenvalues, sorted by magnitude, and the largest structureness in the region.
  cv::Mat l1(roi.size(), CV_32F), l2(roi.size(), CV_32F);
  float max_s2 = 0.f;
  for (int y = 0; y < roi.height; ++y) {
    const float* xx = hessian.xx.ptr<float>(y + roi.y) + roi.x;
    const float* xy = hessian.xy.ptr<float>(y + roi.y) + roi.x;
    const float* yy = hessian.yy.ptr<float>(y + roi.y) + roi.x;
    float* a = l1.ptr<float>(y);
    float* b = l2.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      const float mean = 0.5f * (xx[x] + yy[x]);
      const float half = 0.5f * (xx[x] - yy[x]);
      const float root = std::sqrt(half * half + xy[x] * xy[x]);
      float e1 = mean + root, e2 = mean - root;
      if (std::abs(e1) > std::abs(e2)) std::swap(e1, e2);
      a[x] = e1;
      b[x] = e2;
      max_s2 = std::max(max_s2, e1 * e1 + e2 * e2);
    }
  }
  if (max_s2 <= 0.f) return out;
  const double c = options.c_fraction * std::sqrt(max_s2);
  const float inv_2c2 = static_cast<float>(1.0 / (2.0 * c * c));
  const float inv_2b2 = static_cast<float>(1.0 / (2.0 * options.beta * options.beta));
  for (int y = 0; y < roi.height; ++y) {
    const float* a = l1.ptr<float>(y);
    const float* b = l2.ptr<float>(y);
    float* o = out.ptr<float>(y + roi.y) + roi.x;
    for (int x = 0; x < roi.width; ++x) {
      if (b[x] > 0.f || b[x] == 0.f) continue;
      const float rb = a[x] / b[x];
      const float s2 = a[x] * a[x] + b[x] * b[x];
      o[x] = std::exp(-rb * rb * inv_2b2) * (1.f - std::exp(-s2 * inv_2c2));
    }
  }
  return out;
}

cv::Mat FrangiFilter(const cv::Mat& grey, const FrangiOptions& options) {
  return FrangiResponse(ComputeHessian(grey, options.sigma), options);
}

}  // namespace st::vision
