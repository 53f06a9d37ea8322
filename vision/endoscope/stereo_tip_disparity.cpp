#include "vision/endoscope/stereo_tip_disparity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace st::vision {
namespace {

struct TemplatePixel {
  float dx, dy;  // offset from the left tip, pixels
  float s;       // station along the axis from the tip (towards the handle negative), over the template length
  float b, g, r;
};

// Summed squared BGR difference of the template moved to centre (in the right image) and further by
// slope * s along the epipolar direction epi, over every stride-th pixel; +inf when any sample falls outside.
double Cost(const cv::Mat& right, const std::vector<TemplatePixel>& tpl, const Eigen::Vector2d& centre, size_t stride,
            const Eigen::Vector2d& epi = Eigen::Vector2d::Zero(), double slope = 0, double s_ref = 0) {
  // Truncated: a template pixel on the head's silhouette sees other tissue behind it in the other view
  // (a highlight next to the jaws in one view only), and such outliers must not pull the match.
  constexpr float cap = 3 * 24.0f * 24.0f;
  double sum = 0;
  for (size_t i = 0; i < tpl.size(); i += stride) {
    const TemplatePixel& t = tpl[i];
    const double x = centre.x() + t.dx + slope * (t.s - s_ref) * epi.x(),
                 y = centre.y() + t.dy + slope * (t.s - s_ref) * epi.y();
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= right.cols || y0 + 1 >= right.rows) return std::numeric_limits<double>::infinity();
    const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
    const cv::Vec3b* r0 = right.ptr<cv::Vec3b>(y0) + x0;
    const cv::Vec3b* r1 = right.ptr<cv::Vec3b>(y0 + 1) + x0;
    const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
    const float vb = w00 * r0[0][0] + w01 * r0[1][0] + w10 * r1[0][0] + w11 * r1[1][0] - t.b;
    const float vg = w00 * r0[0][1] + w01 * r0[1][1] + w10 * r1[0][1] + w11 * r1[1][1] - t.g;
    const float vr = w00 * r0[0][2] + w01 * r0[1][2] + w10 * r1[0][2] + w11 * r1[1][2] - t.r;
    sum += std::min(vb * vb + vg * vg + vr * vr, cap);
  }
  return sum;
}

}  // namespace

std::string TipDisparityOptions::Check() const {
  if (!(min_depth_mm > 0 && max_depth_mm > min_depth_mm)) return "need 0 < min_depth_mm < max_depth_mm";
  if (!(behind_widths >= 0 && beyond_widths >= 0)) return "behind_widths and beyond_widths must not be negative";
  if (!(band_widths > 0)) return "band_widths must be positive";
  if (!(min_coverage > 0 && min_coverage <= 1)) return "min_coverage must be in (0, 1]";
  if (min_template_px < 4 || max_template_px < min_template_px) return "need 4 <= min_template_px <= max_template_px";
  return "";
}

std::optional<TipDepth> MatchTipDepth(const StereoCamera& stereo, const cv::Mat& left, const cv::Mat& right,
                                      const InstrumentTrack& shaft, const HeadEnd& head, const TipDisparityOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("TipDisparityOptions: " + e);
  if (left.type() != CV_8UC3 || right.type() != CV_8UC3) throw std::invalid_argument("MatchTipDepth needs 8-bit BGR images");
  const Eigen::Vector2d tip = head.tip_px, ahead = -shaft.axis.dir, side(-ahead.y(), ahead.x());
  const Eigen::Vector2d shaft_end = shaft.tip_px;
  const double width = std::abs(shaft.borders[0].signed_distance(shaft_end) - shaft.borders[1].signed_distance(shaft_end));
  const double s0 = -o.behind_widths * width, s1 = head.end_station_px + o.beyond_widths * width;
  const double band = o.band_widths * width;
  // Template: the instrument's pixels in the oriented box, at their integer positions.
  std::vector<Eigen::Vector2d> corners;
  for (double s : {s0, s1}) {
    for (double v : {-band, band}) corners.push_back(shaft_end + s * ahead + v * side);
  }
  int x0 = left.cols, y0 = left.rows, x1 = -1, y1 = -1;
  for (const auto& c : corners) {
    x0 = std::min(x0, static_cast<int>(std::floor(c.x())));
    y0 = std::min(y0, static_cast<int>(std::floor(c.y())));
    x1 = std::max(x1, static_cast<int>(std::ceil(c.x())));
    y1 = std::max(y1, static_cast<int>(std::ceil(c.y())));
  }
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, left.cols - 1), y1 = std::min(y1, left.rows - 1);
  std::vector<TemplatePixel> tpl;
  for (int y = y0; y <= y1; ++y) {
    const cv::Vec3b* row = left.ptr<cv::Vec3b>(y);
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d d = Eigen::Vector2d(x, y) - shaft_end;
      const double s = d.dot(ahead), v = d.dot(side);
      if (s < s0 || s > s1 || std::abs(v) > band) continue;
      if (head.coverage(row[x]) < o.min_coverage) continue;
      tpl.push_back({static_cast<float>(x - tip.x()), static_cast<float>(y - tip.y()),
                     static_cast<float>((Eigen::Vector2d(x, y) - tip).dot(ahead) / (s1 - s0)), static_cast<float>(row[x][0]),
                     static_cast<float>(row[x][1]), static_cast<float>(row[x][2])});
    }
  }
  if (static_cast<int>(tpl.size()) < o.min_template_px) return std::nullopt;
  const size_t stride = std::max<size_t>(1, tpl.size() / static_cast<size_t>(o.max_template_px));
  // Candidates along the epipolar line, one pixel apart.
  const Eigen::Vector2d n = stereo.left.undistort_to_normalized(tip);
  const Eigen::Vector3d ray(n.x(), n.y(), 1.0);
  auto right_at = [&](double rho) { return stereo.right.project(stereo.right_from_left * (ray / rho)); };
  const double rho0 = 1.0 / o.max_depth_mm, rho1 = 1.0 / o.min_depth_mm;
  const int steps = std::max(3, static_cast<int>(std::ceil((right_at(rho1) - right_at(rho0)).norm())));
  auto rho_of = [&](double k) { return rho0 + (rho1 - rho0) * k / steps; };
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double c = Cost(right, tpl, right_at(rho_of(k)), 4 * stride);
    if (c < best_cost) {
      best_cost = c;
      best = k;
    }
  }
  if (best <= 0 || best >= steps) return std::nullopt;
  // Fine: the tip's shift u (pixels along the epipolar direction from the coarse best) and the change of
  // shift over the template's length v (the shaft nearer or farther than the tip), by coordinate descent
  // with a parabola through three costs and halving steps.
  const Eigen::Vector2d base = right_at(rho_of(best));
  const Eigen::Vector2d epi_step = right_at(rho_of(best + 1)) - base;  // one coarse step, ~1 px
  const double step_px = epi_step.norm();
  const Eigen::Vector2d epi = epi_step / step_px;
  // About the template's mean station s_c the shift and its change are nearly independent; the tip's
  // shift is u - v s_c.
  double s_c = 0;
  for (const auto& t : tpl) s_c += t.s;
  s_c /= static_cast<double>(tpl.size());
  auto cost_at = [&](double u, double v, size_t every) { return Cost(right, tpl, base + u * epi, every, epi, v, s_c); };
  // The change over the template: a grid of half pixels up to a quarter of the disparity either way.
  const double disparity_px = (right_at(rho_of(best)) - tip).norm();
  double u = 0, v = 0, c0 = cost_at(0, 0, stride);
  auto descend = [&](double& x, double h, bool is_u) {
    const double cm = is_u ? cost_at(u - h, v, stride) : cost_at(u, v - h, stride);
    const double cp = is_u ? cost_at(u + h, v, stride) : cost_at(u, v + h, stride);
    if (!std::isfinite(cm) || !std::isfinite(cp)) return false;
    const double den = cm - 2 * c0 + cp;
    const double t = den > 0 ? std::clamp(0.5 * (cm - cp) / den, -1.0, 1.0) : (cm < cp ? -1.0 : 1.0);
    const double saved = x;
    x += t * h;
    const double c = cost_at(u, v, stride);
    if (c <= c0) {
      c0 = c;
    } else {
      x = saved;
    }
    return true;
  };
  // The shift at v = 0 first: with u off, the grid on v would bend the template to make up for it.
  for (double h : {0.5, 0.25, 0.12}) {
    if (!descend(u, h, true)) return std::nullopt;
  }
  for (double g = 0.5; g <= std::max(1.0, 0.25 * disparity_px); g += 0.5) {
    for (double sign : {-1.0, 1.0}) {
      const double c = cost_at(u, sign * g, stride);
      if (c < c0) {
        c0 = c;
        v = sign * g;
      }
    }
  }
  for (double h : {0.5, 0.25, 0.12, 0.06, 0.03}) {
    if (!descend(u, h, true) || !descend(v, h, false)) return std::nullopt;
  }
  u -= v * s_c;
  const double rho = rho_of(best + u / step_px);
  TipDepth out;
  out.depth_mm = 1.0 / rho;
  out.tip_in_left_mm = ray / rho;
  out.right_tip_px = right_at(rho);
  out.template_px = static_cast<int>((tpl.size() + stride - 1) / stride);
  out.rms_level = std::sqrt(std::max(0.0, c0) / (3.0 * out.template_px));
  return out;
}

}  // namespace st::vision
