#include "vision/segmentation/colour_likelihood.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

struct Features {
  float hue_deg, saturation, g_minus_r, b_minus_gr;
};

inline Features Compute(const cv::Vec3b& p) {
  const float b = p[0], g = p[1], r = p[2];
  const float mx = std::max({b, g, r}), mn = std::min({b, g, r}), c = mx - mn;
  float h = 0;
  if (c > 0) {
    if (mx == r) h = 60.0f * std::fmod((g - b) / c + 6.0f, 6.0f);
    else if (mx == g) h = 60.0f * ((b - r) / c + 2.0f);
    else h = 60.0f * ((r - g) / c + 4.0f);
  }
  return {h, mx > 0 ? c / mx : 0.0f, g - r, b - (g + r)};
}

inline float HueDistance(float a, float b) {
  const float d = std::abs(a - b);
  return std::min(d, 360.0f - d);
}

// Median and 1.4826 MAD of v (reordered).
std::pair<double, double> Robust(std::vector<float>& v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double m = v[mid];
  for (auto& x : v) x = std::abs(x - static_cast<float>(m));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  return {m, 1.4826 * v[mid]};
}

// Circular median of hues: rotate so the circular mean sits at 180, take the linear median, rotate back.
std::pair<double, double> RobustHue(std::vector<float>& hues) {
  double sx = 0, sy = 0;
  for (float h : hues) {
    sx += std::cos(h * M_PI / 180.0);
    sy += std::sin(h * M_PI / 180.0);
  }
  const double mean = std::atan2(sy, sx) * 180.0 / M_PI;
  for (auto& h : hues) h = static_cast<float>(std::fmod(h - mean + 540.0, 360.0));
  auto [m, s] = Robust(hues);
  return {std::fmod(m + mean - 180.0 + 720.0, 360.0), s};
}

}  // namespace

std::string ColourLikelihoodOptions::Check() const {
  for (double w : {w_saturation, w_hue, w_g_minus_r, w_b_minus_gr, w_tissue_distance})
    if (!(w >= 0)) return "feature weights must be >= 0";
  if (!(w_saturation + w_hue + w_g_minus_r + w_b_minus_gr + w_tissue_distance > 0)) return "at least one feature weight must be positive";
  if (!(z_half > 0)) return "z_half must be > 0";
  if (exclusion_margin_px < 0 || exclusion_margin_px > 200) return "exclusion_margin_px must be in [0, 200]";
  if (sample_stride < 1 || sample_stride > 32) return "sample_stride must be in [1, 32]";
  if (!(min_hue_scale_deg > 0 && min_saturation_scale > 0 && min_grey_scale > 0)) return "scale floors must be > 0";
  return "";
}

TissueColourModel EstimateTissueColour(const cv::Mat& bgr, const cv::Mat& prior_mask, const ColourLikelihoodOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("colour likelihood options: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("tissue colour: the image must be 8-bit BGR");
  // The exclusion zone on the sample grid: the prior shrunk by area (a cell with any prior pixel stays
  // non-zero) and dilated by the margin in grid cells, far cheaper than a dilation at full size.
  const int stride = options.sample_stride;
  const cv::Size grid((bgr.cols + stride - 1) / stride, (bgr.rows + stride - 1) / stride);
  cv::Mat excluded;
  if (!prior_mask.empty()) {
    if (prior_mask.size() != bgr.size() || prior_mask.type() != CV_8U) throw std::invalid_argument("tissue colour: the prior mask must be CV_8U of the image's size");
    cv::Mat padded;
    cv::copyMakeBorder(prior_mask, padded, 0, grid.height * stride - bgr.rows, 0, grid.width * stride - bgr.cols, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::resize(padded, excluded, grid, 0, 0, cv::INTER_AREA);
    const int r = (options.exclusion_margin_px + stride - 1) / stride;
    cv::dilate(excluded, excluded, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  std::vector<float> hue, sat, o1, o2, ch[3];
  for (int v = 0; v < bgr.rows; v += stride) {
    const auto* row = bgr.ptr<cv::Vec3b>(v);
    const uchar* ex = excluded.empty() ? nullptr : excluded.ptr<uchar>(v / stride);
    for (int u = 0; u < bgr.cols; u += stride) {
      if (ex && ex[u / stride]) continue;
      const Features f = Compute(row[u]);
      hue.push_back(f.hue_deg);
      sat.push_back(f.saturation);
      o1.push_back(f.g_minus_r);
      o2.push_back(f.b_minus_gr);
      for (int c = 0; c < 3; ++c) ch[c].push_back(row[u][c]);
    }
  }
  if (hue.size() < 100) throw std::invalid_argument("tissue colour: fewer than 100 pixels outside the prior");
  TissueColourModel m;
  m.samples = static_cast<int>(hue.size());
  auto [h, hs] = RobustHue(hue);
  auto [s, ss] = Robust(sat);
  auto [a, as] = Robust(o1);
  auto [b, bs] = Robust(o2);
  m.hue_deg = h;
  m.saturation = s;
  m.g_minus_r = a;
  m.b_minus_gr = b;
  m.hue_scale = std::max(hs, options.min_hue_scale_deg);
  m.saturation_scale = std::max(ss, options.min_saturation_scale);
  m.g_minus_r_scale = std::max(as, options.min_grey_scale);
  m.b_minus_gr_scale = std::max(bs, options.min_grey_scale);
  double scale2 = 0;
  for (int c = 0; c < 3; ++c) {
    auto [mc, sc] = Robust(ch[c]);
    m.bgr[static_cast<size_t>(c)] = mc;
    scale2 += sc * sc;
  }
  // The Euclidean distance of a tissue pixel from the median colour scales with the root of the summed
  // channel variances.
  m.bgr_scale = std::max(std::sqrt(scale2), options.min_grey_scale);
  return m;
}

cv::Mat ToolLikelihood(const cv::Mat& bgr, const TissueColourModel& t, const ColourLikelihoodOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("colour likelihood options: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("tool likelihood: the image must be 8-bit BGR");
  const double wsum = options.w_saturation + options.w_hue + options.w_g_minus_r + options.w_b_minus_gr + options.w_tissue_distance;
  const float ws = static_cast<float>(options.w_saturation / wsum), wh = static_cast<float>(options.w_hue / wsum),
              w1 = static_cast<float>(options.w_g_minus_r / wsum), w2 = static_cast<float>(options.w_b_minus_gr / wsum),
              wd = static_cast<float>(options.w_tissue_distance / wsum);
  const float ms = static_cast<float>(t.saturation), is = static_cast<float>(1.0 / t.saturation_scale);
  const float mh = static_cast<float>(t.hue_deg), ih = static_cast<float>(1.0 / t.hue_scale);
  const float m1 = static_cast<float>(t.g_minus_r), i1 = static_cast<float>(1.0 / t.g_minus_r_scale);
  const float m2 = static_cast<float>(t.b_minus_gr), i2 = static_cast<float>(1.0 / t.b_minus_gr_scale);
  const float mb = static_cast<float>(t.bgr[0]), mg = static_cast<float>(t.bgr[1]), mr = static_cast<float>(t.bgr[2]);
  const float id = static_cast<float>(1.0 / t.bgr_scale);
  const float half2 = static_cast<float>(options.z_half * options.z_half);
  cv::Mat q(bgr.size(), CV_32F);
  for (int v = 0; v < bgr.rows; ++v) {
    const auto* row = bgr.ptr<cv::Vec3b>(v);
    float* out = q.ptr<float>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const Features f = Compute(row[u]);
      const float zs = std::max(0.0f, (ms - f.saturation) * is);
      const float zh = HueDistance(f.hue_deg, mh) * ih * std::min(1.0f, f.saturation / 0.15f);
      const float z1 = std::abs(f.g_minus_r - m1) * i1, z2 = std::abs(f.b_minus_gr - m2) * i2;
      const float db = row[u][0] - mb, dg = row[u][1] - mg, dr = row[u][2] - mr;
      const float zd = std::sqrt(db * db + dg * dg + dr * dr) * id;
      const float z = ws * zs + wh * zh + w1 * z1 + w2 * z2 + wd * zd;
      out[u] = z * z / (z * z + half2);
    }
  }
  return q;
}

}  // namespace st::vision
