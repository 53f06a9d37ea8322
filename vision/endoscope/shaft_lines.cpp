#include "vision/endoscope/shaft_lines.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Vote {
  Eigen::Vector2d p;  // full-image pixels
  double u, v;        // box frame
  double w;           // Frangi response
};

// Weighted total least squares line through the votes (direction = principal axis).
std::optional<ImageLine> FitLine(const std::vector<const Vote*>& votes) {
  double sw = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vote* v : votes) {
    sw += v->w;
    mean += v->w * v->p;
  }
  if (votes.size() < 3 || sw <= 0) return std::nullopt;
  mean /= sw;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vote* v : votes) cov += v->w * (v->p - mean) * (v->p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  ImageLine line;
  line.point_px = mean;
  line.dir = eig.eigenvectors().col(1).normalized();
  return line;
}

struct BorderResult {
  ImageLine line;
  double support = 0;  // share of the box length with votes near the line
};

std::optional<BorderResult> FindBorder(const std::vector<Vote>& votes, const Eigen::Vector2d& centre,
                                       const Eigen::Vector2d& d, const Eigen::Vector2d& n, double half_length,
                                       double half_width, double full_per_frangi_px, const ShaftLineOptions& o) {
  if (votes.empty()) return std::nullopt;
  const int tilts = static_cast<int>(std::floor(o.max_tilt_deg / o.tilt_step_deg)) * 2 + 1;
  const double bin_px = 0.5 * full_per_frangi_px;
  const int bins = static_cast<int>(std::ceil(2 * half_width / bin_px)) + 3;
  std::vector<double> acc(static_cast<size_t>(tilts * bins), 0.0);
  std::vector<double> cs(tilts), sn(tilts);
  for (int t = 0; t < tilts; ++t) {
    const double phi = (t - tilts / 2) * o.tilt_step_deg * kPi / 180.0;
    cs[t] = std::cos(phi);
    sn[t] = std::sin(phi);
  }
  for (const Vote& v : votes) {
    for (int t = 0; t < tilts; ++t) {
      const double off = v.v * cs[t] - v.u * sn[t];
      const int b = static_cast<int>(std::lround((off + half_width) / bin_px)) + 1;
      if (b >= 0 && b < bins) acc[static_cast<size_t>(t * bins + b)] += v.w;
    }
  }
  // Smooth over neighbouring offsets so a border straddling two bins is not split.
  size_t best = 0;
  double best_score = -1;
  for (int t = 0; t < tilts; ++t) {
    for (int b = 1; b + 1 < bins; ++b) {
      const size_t i = static_cast<size_t>(t * bins + b);
      const double s = acc[i] + 0.5 * (acc[i - 1] + acc[i + 1]);
      if (s > best_score) {
        best_score = s;
        best = i;
      }
    }
  }
  if (best_score <= 0) return std::nullopt;
  const int bt = static_cast<int>(best) / bins;
  const double boff = (static_cast<int>(best) % bins - 1) * bin_px - half_width;
  // Votes in the band around the Hough line refine it.
  const double band = o.refine_band_px * full_per_frangi_px;
  std::vector<const Vote*> near;
  std::vector<int> covered(static_cast<size_t>(std::ceil(2 * half_length / full_per_frangi_px)) + 1, 0);
  for (const Vote& v : votes) {
    if (std::abs(v.v * cs[bt] - v.u * sn[bt] - boff) > band) continue;
    near.push_back(&v);
    const int k = static_cast<int>((v.u + half_length) / full_per_frangi_px);
    if (k >= 0 && k < static_cast<int>(covered.size())) covered[static_cast<size_t>(k)] = 1;
  }
  auto line = FitLine(near);
  if (!line) return std::nullopt;
  if (line->dir.dot(d) < 0) line->dir = -line->dir;
  // Keep the refined line close to the Hough one; a fit dragged off by clutter falls back to Hough.
  if (std::acos(std::clamp(line->dir.dot(d), -1.0, 1.0)) > (o.max_tilt_deg + o.tilt_step_deg) * kPi / 180.0) {
    line->dir = (cs[bt] * d + sn[bt] * n).normalized();
    line->point_px = centre + boff / cs[bt] * n;
  }
  BorderResult r;
  r.line = *line;
  r.support = static_cast<double>(std::count(covered.begin(), covered.end(), 1)) / static_cast<double>(covered.size());
  return r;
}

// Point of line a at parameter where it crosses the line through c along n.
Eigen::Vector2d CrossAt(const ImageLine& a, const Eigen::Vector2d& c, const Eigen::Vector2d& n) {
  // a.point + s a.dir = c + t n
  Eigen::Matrix2d m;
  m << a.dir, -n;
  const Eigen::Vector2d st = m.colPivHouseholderQr().solve(c - a.point_px);
  return a.point_px + st(0) * a.dir;
}

double DistanceToRectBorder(const Eigen::Vector2d& p, const cv::Rect& r) {
  return std::min({p.x() - r.x, r.x + r.width - 1 - p.x(), p.y() - r.y, r.y + r.height - 1 - p.y()});
}

}  // namespace

std::string ShaftLineOptions::Check() const {
  if (!(max_tilt_deg > 0 && max_tilt_deg < 45)) return "max_tilt_deg must be in (0, 45)";
  if (!(tilt_step_deg > 0 && tilt_step_deg <= max_tilt_deg)) return "tilt_step_deg must be in (0, max_tilt_deg]";
  if (!(max_border_angle_deg > 0 && max_border_angle_deg < 45)) return "max_border_angle_deg must be in (0, 45)";
  if (!(min_response >= 0 && min_response < 1)) return "min_response must be in [0, 1)";
  if (!(widen_factor >= 1)) return "widen_factor must be at least 1";
  if (!(refine_band_px > 0)) return "refine_band_px must be positive";
  if (!(min_border_support >= 0 && min_border_support <= 1)) return "min_border_support must be in [0, 1]";
  if (!(head_width_ratio > 0 && head_width_ratio <= 1)) return "head_width_ratio must be in (0, 1]";
  if (!(max_gap_ratio >= 0)) return "max_gap_ratio must not be negative";
  if (!(max_head_ratio > 0)) return "max_head_ratio must be positive";
  if (!(min_confidence >= 0 && min_confidence <= 1)) return "min_confidence must be in [0, 1]";
  return "";
}

std::optional<ShaftFit> FitShaftInBox(const cv::Mat& frangi, double s, const cv::Mat& mask, double ms,
                                      const cv::RotatedRect& box, const cv::Rect& fov, const ShaftLineOptions& o) {
  if (mask.type() != CV_8U || !(ms > 0)) throw std::invalid_argument("FitShaftInBox needs a CV_8U tool mask and its scale");
  if (const std::string err = o.Check(); !err.empty()) throw std::invalid_argument("ShaftLineOptions: " + err);
  if (frangi.type() != CV_32F) throw std::invalid_argument("FitShaftInBox needs a CV_32F Frangi response");
  if (!(s > 0)) throw std::invalid_argument("FitShaftInBox: full_per_frangi_px must be positive");
  // Box frame: d along the long side.
  const double angle = box.angle * kPi / 180.0;
  Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double half_length = 0.5 * box.size.width, half_width = 0.5 * box.size.height;
  if (box.size.height > box.size.width) {
    d = Eigen::Vector2d(-d.y(), d.x());
    std::swap(half_length, half_width);
  }
  const Eigen::Vector2d n(-d.y(), d.x());
  const Eigen::Vector2d c(box.center.x, box.center.y);
  const double wide = half_width * o.widen_factor + 2 * s;
  const double long_half = half_length + half_width;

  // Votes of each half of the widened box.
  std::vector<Vote> halves[2];
  const cv::Rect bounds = cv::RotatedRect(box.center, cv::Size2f(static_cast<float>(2 * long_half), static_cast<float>(2 * wide)),
                                          static_cast<float>(std::atan2(d.y(), d.x()) * 180.0 / kPi))
                              .boundingRect();
  const int fx0 = std::max(0, static_cast<int>(std::floor(bounds.x / s)));
  const int fy0 = std::max(0, static_cast<int>(std::floor(bounds.y / s)));
  const int fx1 = std::min(frangi.cols, static_cast<int>(std::ceil((bounds.x + bounds.width) / s)) + 1);
  const int fy1 = std::min(frangi.rows, static_cast<int>(std::ceil((bounds.y + bounds.height) / s)) + 1);
  const double offset = 0.5 * (s - 1.0);  // centre of a reduced pixel in full pixels
  for (int y = fy0; y < fy1; ++y) {
    const float* row = frangi.ptr<float>(y);
    for (int x = fx0; x < fx1; ++x) {
      if (row[x] <= o.min_response) continue;
      const Eigen::Vector2d p(x * s + offset, y * s + offset);
      const double u = (p - c).dot(d), v = (p - c).dot(n);
      if (std::abs(u) > long_half || std::abs(v) > wide) continue;
      halves[v < 0 ? 0 : 1].push_back({p, u, v, row[x]});
    }
  }
  auto b0 = FindBorder(halves[0], c, d, n, long_half, wide, s, o);
  auto b1 = FindBorder(halves[1], c, d, n, long_half, wide, s, o);
  if (!b0 || !b1) return std::nullopt;
  if (b0->support < o.min_border_support || b1->support < o.min_border_support) return std::nullopt;
  const double between = std::acos(std::clamp(b0->line.dir.dot(b1->line.dir), -1.0, 1.0));
  if (between > o.max_border_angle_deg * kPi / 180.0) return std::nullopt;
  const Eigen::Vector2d p0 = CrossAt(b0->line, c, n), p1 = CrossAt(b1->line, c, n);
  const double width = (p1 - p0).dot(n);
  if (width < 2 * s) return std::nullopt;

  ShaftFit fit;
  fit.width_px = width;
  ImageLine axis;
  axis.point_px = 0.5 * (p0 + p1);
  axis.dir = (b0->line.dir + b1->line.dir).normalized();
  // The handle side is the box end nearer the border of the view.
  const Eigen::Vector2d end_a = axis.point_px + half_length * axis.dir, end_b = axis.point_px - half_length * axis.dir;
  if (DistanceToRectBorder(end_b, fov) < DistanceToRectBorder(end_a, fov)) axis.dir = -axis.dir;
  const Eigen::Vector2d to_tip = -axis.dir;

  // Tip: the strongest Frangi response along the axis, from the box centre to beyond its tip end.
  double best = -1, best_u = half_length;
  const double band = std::max(s, 0.25 * width);
  for (double u = 0; u <= half_length + half_width; u += 0.5 * s) {
    const Eigen::Vector2d q = axis.point_px + u * to_tip;
    double response = 0;
    for (double v = -band; v <= band; v += s) {
      const Eigen::Vector2d r = q + v * Eigen::Vector2d(-to_tip.y(), to_tip.x());
      const double gx = (r.x() - offset) / s + 0.5, gy = (r.y() - offset) / s + 0.5;
      if (gx < 0 || gy < 0) continue;
      const int fx = static_cast<int>(gx), fy = static_cast<int>(gy);
      if (fx >= frangi.cols || fy >= frangi.rows) continue;
      response = std::max(response, static_cast<double>(frangi.at<float>(fy, fx)));
    }
    if (response > best) {
      best = response;
      best_u = u;
    }
  }
  fit.frangi_tip_px = axis.point_px + best_u * to_tip;

  // Low-chroma width profile along the axis, towards the tip, from the box centre.
  auto in_mask = [&](const Eigen::Vector2d& p) {
    const double fx = (p.x() - 0.5 * (ms - 1.0)) / ms + 0.5, fy = (p.y() - 0.5 * (ms - 1.0)) / ms + 0.5;
    if (fx < 0 || fy < 0) return false;
    const int mx = static_cast<int>(fx), my = static_cast<int>(fy);
    return mx >= 0 && my >= 0 && mx < mask.cols && my < mask.rows && mask.at<uchar>(my, mx) != 0;
  };
  const Eigen::Vector2d across(-to_tip.y(), to_tip.x());
  const double step = ms;
  // Low-chroma width across the axis through q, within 0.75 border widths each side.
  auto mask_width = [&](const Eigen::Vector2d& q) {
    int on = 0;
    for (double v = -0.75 * width; v <= 0.75 * width; v += step) on += in_mask(q + v * across) ? 1 : 0;
    return on * step;
  };
  // The tube's own width: the median over the handle half of the box (the borders, found on the Frangi
  // response beside the edges, overestimate it by about the filter's scale).
  std::vector<double> tube;
  for (double u = -half_length; u <= 0; u += step) tube.push_back(mask_width(axis.point_px + u * to_tip));
  std::nth_element(tube.begin(), tube.begin() + static_cast<long>(tube.size() / 2), tube.end());
  const double tube_width = tube.empty() ? width : std::max(tube[tube.size() / 2], 2.0 * ms);
  // Gap tolerance, core band and head length in units of the tube's own width, not of the border
  // distance (which the Frangi scale inflates): a gap of half the inflated width let the run jump from
  // the jaw tips across tissue to a specular beyond them.
  const double max_gap = o.max_gap_ratio * tube_width;
  const double core_offset = 0.3 * tube_width;  // open jaws: prongs about 0.3 tube widths off the axis
  double distal_u = 0, end_u = -1, gap = 0, narrow_since = -1;
  // The run is bounded by the box too (to its far end and as far again): letting it go on to the border
  // of the view lost more on the real sequence (pale tissue continuing a tool) than it won on rendered
  // frames whose region box held only the handle part of the shaft.
  const double max_u = 2.0 * (half_length + half_width);
  bool run_ended = false;
  for (double u = 0; u <= max_u; u += step) {
    const Eigen::Vector2d q = axis.point_px + u * to_tip;
    if (!fov.contains(cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y())))) break;
    const bool core = in_mask(q) || in_mask(q + core_offset * across) || in_mask(q - core_offset * across);
    if (core) {
      distal_u = u;
      gap = 0;
    } else if ((gap += step) > max_gap) {
      run_ended = true;
      break;
    }
    // Instrument heads (jaws, clevis, hook) are at most max_head_ratio tube widths long: a longer run is
    // tissue or speculars touching the tool.
    if (end_u >= 0 && u - end_u > o.max_head_ratio * tube_width) {
      run_ended = true;
      break;
    }
    // The tube ends where the tool stays narrower than it over half a width (not a single speckle).
    if (mask_width(q) < o.head_width_ratio * tube_width) {
      if (narrow_since < 0) narrow_since = u;
      if (end_u < 0 && u - narrow_since >= 0.5 * tube_width) end_u = narrow_since;
    } else {
      narrow_since = -1;
    }
  }
  if (end_u < 0 || end_u > distal_u) end_u = distal_u;
  fit.tube_width_px = tube_width;
  fit.run_bounded_by_box = !run_ended;
  fit.distal_px = axis.point_px + distal_u * to_tip;
  fit.shaft_end_px = axis.point_px + end_u * to_tip;
  switch (o.tip_rule) {
    case TipRule::kFrangiMax: fit.track.tip_px = fit.frangi_tip_px; break;
    case TipRule::kHeadCentre: fit.track.tip_px = 0.5 * (fit.distal_px + fit.shaft_end_px); break;
    case TipRule::kDistalEnd: fit.track.tip_px = fit.distal_px; break;
  }
  fit.track.axis = axis;
  fit.track.borders = {b0->line, b1->line};
  for (ImageLine& b : fit.track.borders) {
    if (b.dir.dot(axis.dir) < 0) b.dir = -b.dir;  // borders run like the axis, tip towards handle
  }
  // Region contrast: the tool mask fills the band between the borders and not the bands just outside
  // (one outside band may hold a shadow, so the emptier one counts). Text, speculars and tissue folds
  // between two parallel edges fail this.
  int in_on = 0, in_n = 0, out_on[2] = {0, 0}, out_n = 0;
  for (double u = -half_length; u <= distal_u; u += step) {
    const Eigen::Vector2d q = axis.point_px + u * to_tip;
    for (double v = -0.35 * width; v <= 0.35 * width; v += step) {
      ++in_n;
      in_on += in_mask(q + v * across) ? 1 : 0;
    }
    for (double v = 0.65 * width; v <= 0.95 * width; v += step) {
      ++out_n;
      out_on[0] += in_mask(q + v * across) ? 1 : 0;
      out_on[1] += in_mask(q - v * across) ? 1 : 0;
    }
  }
  const double fill_in = in_n ? static_cast<double>(in_on) / in_n : 0.0;
  const double fill_out = out_n ? static_cast<double>(std::min(out_on[0], out_on[1])) / out_n : 1.0;
  const double contrast = std::clamp(fill_in - fill_out, 0.0, 1.0);
  fit.track.confidence = std::clamp(0.5 * (b0->support + b1->support), 0.0, 1.0) * contrast;
  if (fit.track.confidence < o.min_confidence) return std::nullopt;
  return fit;
}

}  // namespace st::vision
