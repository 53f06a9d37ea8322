#include "vision/segmentation/phase_correlation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

void SwapQuadrants(cv::Mat& m) {
  const int cx = m.cols / 2, cy = m.rows / 2;
  cv::Mat out(m.size(), m.type());
  const int w0 = m.cols - cx, h0 = m.rows - cy;
  m(cv::Rect(0, 0, w0, h0)).copyTo(out(cv::Rect(cx, cy, w0, h0)));
  m(cv::Rect(w0, 0, cx, h0)).copyTo(out(cv::Rect(0, cy, cx, h0)));
  m(cv::Rect(0, h0, w0, cy)).copyTo(out(cv::Rect(cx, 0, w0, cy)));
  m(cv::Rect(w0, h0, cx, cy)).copyTo(out(cv::Rect(0, 0, cx, cy)));
  m = out;
}

namespace {

double Parabola(double left, double centre, double right) {
  const double den = left - 2 * centre + right;
  if (std::abs(den) < 1e-12) return 0;
  const double d = 0.5 * (left - right) / den;
  return std::clamp(d, -0.5, 0.5);
}

}  // namespace

cv::Mat CorrelationSurface(const cv::Mat& a, const cv::Mat& b, double whitening) {
  if (a.empty() || a.type() != CV_32F || b.type() != CV_32F || a.size() != b.size())
    throw std::invalid_argument("correlation surface: a and b must be CV_32F of one size");
  if (!(whitening >= 0 && whitening <= 1)) throw std::invalid_argument("correlation surface: whitening must be in [0, 1]");
  cv::Mat fa, fb, c;
  cv::dft(a, fa, cv::DFT_COMPLEX_OUTPUT);
  cv::dft(b, fb, cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(fa, fb, c, 0, /*conjB=*/true);
  if (whitening > 0) {
    for (int v = 0; v < c.rows; ++v) {
      auto* p = c.ptr<cv::Vec2f>(v);
      for (int u = 0; u < c.cols; ++u) {
        const float mag = std::hypot(p[u][0], p[u][1]);
        const float k = 1.0f / (std::pow(mag, static_cast<float>(whitening)) + 1e-9f);
        p[u] *= k;
      }
    }
  }
  cv::Mat r;
  cv::idft(c, r, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  SwapQuadrants(r);
  return r;
}

CorrelationPeak FindPeak(const cv::Mat& surface, int max_x, int max_y, const std::function<double(double, double)>& penalty) {
  if (surface.empty() || surface.type() != CV_32F) throw std::invalid_argument("correlation peak: the surface must be CV_32F");
  const int cx = surface.cols / 2, cy = surface.rows / 2;
  max_x = std::clamp(max_x, 0, cx - 1);
  max_y = std::clamp(max_y, 0, cy - 1);
  CorrelationPeak best;
  best.weighted = -1e300;
  int bu = cx, bv = cy;
  for (int dy = -max_y; dy <= max_y; ++dy) {
    const float* row = surface.ptr<float>(cy + dy);
    for (int dx = -max_x; dx <= max_x; ++dx) {
      const double r = row[cx + dx];
      const double w = r > 0 ? r * penalty(dx, dy) : r;
      if (w > best.weighted) {
        best.weighted = w;
        best.value = r;
        bu = cx + dx;
        bv = cy + dy;
      }
    }
  }
  auto at = [&](int v, int u) { return static_cast<double>(surface.at<float>((v + surface.rows) % surface.rows, (u + surface.cols) % surface.cols)); };
  const double sx = Parabola(at(bv, bu - 1), at(bv, bu), at(bv, bu + 1));
  const double sy = Parabola(at(bv - 1, bu), at(bv, bu), at(bv + 1, bu));
  best.shift = Eigen::Vector2d(bu - cx + sx, bv - cy + sy);
  return best;
}

cv::Mat Windowed(const cv::Mat& image_f32, const cv::Mat& hann) {
  if (image_f32.type() != CV_32F || hann.size() != image_f32.size()) throw std::invalid_argument("windowed: CV_32F image of the window's size expected");
  cv::Mat out = image_f32 - cv::mean(image_f32)[0];
  cv::multiply(out, hann, out);
  return out;
}

}  // namespace st::vision
