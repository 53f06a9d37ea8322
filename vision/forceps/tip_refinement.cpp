#include "vision/forceps/tip_refinement.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "vision/forceps/shaft_axis.h"

namespace st::vision {
namespace {

// Mean R - G over three pixels across the direction n at p; a large value outside the image.
double RedMinusGreen(const cv::Mat& bgr, const Eigen::Vector2d& p, const Eigen::Vector2d& n) {
  double sum = 0;
  for (int k = -1; k <= 1; ++k) {
    const int x = static_cast<int>(std::lround(p.x() + k * n.x())), y = static_cast<int>(std::lround(p.y() + k * n.y()));
    if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) return 1e9;
    const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
    sum += static_cast<double>(c[2]) - static_cast<double>(c[1]);
  }
  return sum / 3.0;
}

// The walk's channel at p, bilinear: the chroma (max - min of B, G, R) with options.chroma_walk, else R - G
// (ProfileSample); nullopt outside the image.
std::optional<double> WalkSample(const cv::Mat& bgr, const Eigen::Vector2d& p, const TipRefinementOptions& o) {
  if (!o.chroma_walk) return ProfileSample(bgr, p);
  return BilinearSample(bgr, p, [&](int u, int v) {
    const cv::Vec3b b = bgr.at<cv::Vec3b>(v, u);
    return static_cast<double>(std::max({b[0], b[1], b[2]}) - std::min({b[0], b[1], b[2]}));
  });
}

// The walk channel's median on the line joint + s u + offset n, s over [from, to] px in 1 px steps; nullopt
// when fewer than half the samples lie in the image.
std::optional<double> MedianWalkSample(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
                                       double offset, double from, double to, const TipRefinementOptions& o) {
  std::vector<double> v;
  int total = 0;
  for (double s = from; s <= to; s += 1.0, ++total)
    if (const auto r = WalkSample(bgr, joint + s * u + offset * n, o)) v.push_back(*r);
  if (v.empty() || 2 * v.size() < static_cast<size_t>(total)) return std::nullopt;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The level between jaw and tissue for this jaw, or nullopt when they are too alike to tell (then the
// fixed limit): the jaw's level on its centre line over its inner part, the tissue's beside it on the
// redder side (the other side may be the other jaw).
std::optional<double> JawTissueLevel(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& u, const Eigen::Vector2d& n, double len,
                                     const TipRefinementOptions& o) {
  const auto jaw = MedianWalkSample(bgr, joint, u, n, 0.0, o.jaw_level_from * len, o.jaw_level_to * len, o);
  const double beside = 2.0 * std::max(1.5, o.half_width_per_length * len) + o.tissue_gap_px;
  const auto a = MedianWalkSample(bgr, joint, u, n, beside, o.jaw_level_from * len, len, o);
  const auto b = MedianWalkSample(bgr, joint, u, n, -beside, o.jaw_level_from * len, len, o);
  if (!jaw || (!a && !b)) return std::nullopt;
  const double tissue = std::max(a.value_or(-1e9), b.value_or(-1e9));
  if (tissue - *jaw < o.min_contrast) return std::nullopt;
  return *jaw + 0.5 * (tissue - *jaw);
}

Eigen::Vector2d Refine(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& tip, const TipRefinementOptions& o) {
  const Eigen::Vector2d ct = tip - joint;
  const double len = ct.norm();
  if (len < 6) return tip;
  const Eigen::Vector2d u = ct / len, n(-u.y(), u.x());
  const std::optional<double> level = o.adaptive_level ? JawTissueLevel(bgr, joint, u, n, len, o) : std::nullopt;
  // With a level between this jaw and its tissue, the centre line's own pixel is compared with it: a
  // tapered jaw's last pixels are narrower than the fixed limit's 3 px mean, which reads tissue there.
  const auto is_tissue = [&](const Eigen::Vector2d& p) {
    if (!level) return RedMinusGreen(bgr, p, n) > o.max_red_minus_green;
    const auto r = WalkSample(bgr, p, o);
    return !r || *r > *level;
  };
  // The walk keeps to the jaw's centre: each step it may move ridge_step_px across, to the least coloured of
  // three points, up to ridge_max_px from the line. The forest places a tip to a grid cell (5 px), so the
  // line from the joint through it may leave a tapered jaw's last pixels before they end.
  const auto colour = [&](double s, double off) {
    const Eigen::Vector2d p = joint + s * u + off * n;
    return (level ? WalkSample(bgr, p, o) : ProfileSample(bgr, p)).value_or(1e9);
  };
  // Walk outwards from half-way along the jaw; the end is the last grey pixel before two tissue pixels.
  double end = -1, end_off = 0, off = 0;
  int tissue = 0;
  for (double s = 0.5 * len; s <= (1.0 + o.max_shift) * len; s += 1.0) {
    if (o.ridge_step_px > 0) {
      double best = colour(s, off), best_off = off;
      for (double d : {-o.ridge_step_px, o.ridge_step_px}) {
        const double r = std::abs(off + d) <= o.ridge_max_px ? colour(s, off + d) : 1e9;
        if (r < best) best = r, best_off = off + d;
      }
      off = best_off;
    }
    if (is_tissue(joint + s * u + off * n)) {
      if (++tissue == 2) break;
    } else {
      tissue = 0;
      end = s, end_off = off;
    }
  }
  if (end < 0 || tissue < 2) return tip;
  const double s = end - std::max(1.5, o.tip_radius_per_length * end);
  if (std::abs(s - len) > o.max_shift * len) return tip;
  return joint + s * u + end_off * (s / end) * n;
}

}  // namespace

std::string TipRefinementOptions::Check() const {
  if (!(max_red_minus_green > 0 && max_red_minus_green < 256)) return "max_red_minus_green must be in (0, 256)";
  if (!(half_width_per_length >= 0 && half_width_per_length < 0.5 && tip_radius_per_length >= 0 && tip_radius_per_length < 0.5))
    return "half_width_per_length and tip_radius_per_length must be in [0, 0.5)";
  if (!(max_shift > 0 && max_shift < 2)) return "max_shift must be in (0, 2)";
  if (!(ridge_step_px >= 0 && ridge_step_px <= 1 && ridge_max_px >= 0)) return "ridge_step_px must be in [0, 1] and ridge_max_px not negative";
  if (!(jaw_level_from > 0 && jaw_level_to > jaw_level_from && jaw_level_to <= 1)) return "need 0 < jaw_level_from < jaw_level_to <= 1";
  if (!(tissue_gap_px >= 0 && min_contrast > 0)) return "tissue_gap_px must not be negative and min_contrast must be positive";
  return "";
}

bool TipOverOtherJaw(const Eigen::Vector2d& joint, const Eigen::Vector2d& tip, const Eigen::Vector2d& other_tip, double half_width_per_length) {
  const Eigen::Vector2d jaw = other_tip - joint;
  const double length = jaw.norm();
  if (length < 1e-9 || (tip - joint).norm() >= length) return false;
  const Eigen::Vector2d u = jaw / length, d = tip - joint;
  const double along = d.dot(u), across = std::abs(u.x() * d.y() - u.y() * d.x());
  return along > 0 && across <= 2.0 * std::max(1.5, half_width_per_length * length);
}

PartPoints RefineTips(const cv::Mat& bgr, const PartPoints& parts, const TipRefinementOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("tip refinement: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) return parts;
  PartPoints out = parts;
  if (!TipOverOtherJaw(parts.joint, parts.left, parts.right, options.half_width_per_length))
    out.left = Refine(bgr, parts.joint, parts.left, options);
  if (!TipOverOtherJaw(parts.joint, parts.right, parts.left, options.half_width_per_length))
    out.right = Refine(bgr, parts.joint, parts.right, options);
  return out;
}

}  // namespace st::vision
