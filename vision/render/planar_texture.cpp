#include "vision/render/planar_texture.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace st::vision {
namespace {

// 2 x 2 box average; an odd last row or column averages with itself (edge replication).
cv::Mat HalfSizeBox(const cv::Mat& src) {
  const int w = (src.cols + 1) / 2, h = (src.rows + 1) / 2;
  cv::Mat dst(h, w, CV_8UC3);
  for (int j = 0; j < h; ++j) {
    const auto* r0 = src.ptr<cv::Vec3b>(std::min(2 * j, src.rows - 1));
    const auto* r1 = src.ptr<cv::Vec3b>(std::min(2 * j + 1, src.rows - 1));
    auto* d = dst.ptr<cv::Vec3b>(j);
    for (int i = 0; i < w; ++i) {
      const int a = 2 * i, b = std::min(2 * i + 1, src.cols - 1);
      for (int c = 0; c < 3; ++c) d[i][c] = static_cast<uchar>((r0[a][c] + r0[b][c] + r1[a][c] + r1[b][c] + 2) / 4);
    }
  }
  return dst;
}

// One level down: each texel is the separable binomial [1 5 10 10 5 1] / 32 of the level above, centred
// between texels 2i and 2i+1 (so the texel centres keep the convention of the header), edges replicated.
// A 2 x 2 box would do the same job with less blur, but box-filtered texels read back by bilinear
// interpolation move a printed edge by up to 0.086 of a texel depending on where the edge falls in the
// texel grid; a poster's regular pitch turns that into a systematic warp of the printed geometry (seen as
// a bias of 0.05 degree per unit of tilt in the trocar pose). The binomial cuts it to 0.033 of a texel.
cv::Mat HalfSizeBinomial(const cv::Mat& src) {
  static constexpr std::array<float, 6> kWeights{1 / 32.f, 5 / 32.f, 10 / 32.f, 10 / 32.f, 5 / 32.f, 1 / 32.f};
  const int w = (src.cols + 1) / 2, h = (src.rows + 1) / 2;
  auto clamp = [](int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); };
  cv::Mat across(src.rows, w, CV_32FC3);  // horizontal pass
  for (int y = 0; y < src.rows; ++y) {
    const auto* s = src.ptr<cv::Vec3b>(y);
    auto* d = across.ptr<cv::Vec3f>(y);
    for (int i = 0; i < w; ++i) {
      cv::Vec3f sum(0, 0, 0);
      for (int k = 0; k < 6; ++k) {
        const cv::Vec3b& t = s[clamp(2 * i - 2 + k, src.cols)];
        sum += kWeights[k] * cv::Vec3f(t[0], t[1], t[2]);
      }
      d[i] = sum;
    }
  }
  cv::Mat dst(h, w, CV_8UC3);
  for (int j = 0; j < h; ++j) {
    std::array<const cv::Vec3f*, 6> rows;
    for (int k = 0; k < 6; ++k) rows[k] = across.ptr<cv::Vec3f>(clamp(2 * j - 2 + k, src.rows));
    auto* d = dst.ptr<cv::Vec3b>(j);
    for (int i = 0; i < w; ++i) {
      cv::Vec3f sum(0, 0, 0);
      for (int k = 0; k < 6; ++k) sum += kWeights[k] * rows[k][i];
      for (int c = 0; c < 3; ++c) d[i][c] = cv::saturate_cast<uchar>(sum[c]);
    }
  }
  return dst;
}

}  // namespace

PlanarTexture::PlanarTexture(const cv::Mat& image, const Eigen::Vector2d& top_left_mm, double mm_per_texel, MipFilter filter)
    : top_left_mm_(top_left_mm), mm_per_texel_(mm_per_texel), inv_mm_per_texel_(static_cast<float>(1.0 / mm_per_texel)) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("planar texture needs a non-empty 8-bit BGR image");
  if (!(mm_per_texel > 0)) throw std::invalid_argument("planar texture scale must be positive");
  std::vector<cv::Mat> pyramid{image};
  while (pyramid.back().cols > 2 || pyramid.back().rows > 2)
    pyramid.push_back(filter == MipFilter::kBinomial ? HalfSizeBinomial(pyramid.back()) : HalfSizeBox(pyramid.back()));
  if (pyramid.size() > static_cast<size_t>(kMaxLevels)) throw std::invalid_argument("planar texture is too large for its mip tables");
  // One continuous buffer for all levels, plus a texel of padding so that a 4-byte read at the last
  // texel stays inside it.
  size_t total = 3;
  for (const auto& level : pyramid) total += level.total() * 3;
  buffer_.create(1, static_cast<int>(std::min<size_t>(total, static_cast<size_t>(std::numeric_limits<int>::max()))), CV_8U);
  if (buffer_.total() != total) throw std::invalid_argument("planar texture is too large");
  buffer_.setTo(0);
  size_t at = 0;
  tables_.data = buffer_.data;
  tables_.levels = static_cast<int>(pyramid.size());
  tables_.gatherable = total < (1u << 30);
  for (const auto& level : pyramid) {
    cv::Mat header(level.rows, level.cols, CV_8UC3, buffer_.data + at);
    level.copyTo(header);
    levels_.push_back(header);
    at += level.total() * 3;
  }
  for (size_t l = 0; l < levels_.size(); ++l) {
    const cv::Mat& img = levels_[l];
    LevelView v;
    v.data = img.data;
    v.step = img.step[0];
    v.du = img.cols > 1 ? 3 : 0;
    v.dv = img.rows > 1 ? img.step[0] : 0;
    v.scale = 1.0f / static_cast<float>(1 << l);
    v.offset = 0.5f * static_cast<float>((1 << l) - 1);
    v.umax = static_cast<float>(img.cols - 1);
    v.vmax = static_cast<float>(img.rows - 1);
    v.iumax = std::max(img.cols - 2, 0);
    v.ivmax = std::max(img.rows - 2, 0);
    views_.push_back(v);
    tables_.scale[l] = v.scale;
    tables_.offset[l] = v.offset;
    tables_.umax[l] = v.umax;
    tables_.vmax[l] = v.vmax;
    tables_.base[l] = static_cast<int>(std::min<ptrdiff_t>(img.data - buffer_.data, std::numeric_limits<int>::max()));
    tables_.step[l] = static_cast<int>(std::min<size_t>(v.step, std::numeric_limits<int>::max()));
    tables_.du[l] = static_cast<int>(v.du);
    tables_.dv[l] = static_cast<int>(std::min<size_t>(v.dv, std::numeric_limits<int>::max()));
    tables_.iumax[l] = v.iumax;
    tables_.ivmax[l] = v.ivmax;
  }
  min_x_ = top_left_mm.x() - 0.5 * mm_per_texel;
  max_x_ = top_left_mm.x() + (image.cols - 0.5) * mm_per_texel;
  max_y_ = top_left_mm.y() + 0.5 * mm_per_texel;
  min_y_ = top_left_mm.y() - (image.rows - 0.5) * mm_per_texel;
}

PlanarTexture PlanarTexture::FromPoster(const PosterMap& map, const cv::Mat& art) {
  if (art.cols != map.png_width_px || art.rows != map.png_height_px)
    throw std::invalid_argument("poster art is " + std::to_string(art.cols) + "x" + std::to_string(art.rows) + " px but the map says " +
                                std::to_string(map.png_width_px) + "x" + std::to_string(map.png_height_px));
  return PlanarTexture(art, map.png_top_left_mm, map.mm_per_px);
}

void PlanarTexture::Sample(float x_mm, float y_mm, float footprint_mm, float* bgr) const {
  const float u0 = (x_mm - static_cast<float>(top_left_mm_.x())) * inv_mm_per_texel_;
  const float v0 = (static_cast<float>(top_left_mm_.y()) - y_mm) * inv_mm_per_texel_;
  const float ratio = footprint_mm * inv_mm_per_texel_;
  if (ratio <= 1.0f) {
    SampleLevel(0, u0, v0, bgr);
    return;
  }
  const float lod = std::min(std::log2(ratio), static_cast<float>(levels_.size() - 1));
  const int l0 = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l0);
  SampleLevel(l0, u0, v0, bgr);
  if (f > 1e-3f && l0 + 1 < static_cast<int>(levels_.size())) {
    float other[3];
    SampleLevel(l0 + 1, u0, v0, other);
    for (int c = 0; c < 3; ++c) bgr[c] += f * (other[c] - bgr[c]);
  }
}

}  // namespace st::vision
