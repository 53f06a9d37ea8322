#include "vision/forceps/shaft_end.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace st::vision {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The offset o along n at which q + o n meets the line (infinite when parallel).
double OffsetToLine(const EdgeLine& line, const Eigen::Vector2d& q, const Eigen::Vector2d& n) {
  const double den = Cross(line.direction, n);
  return std::abs(den) < 1e-9 ? std::numeric_limits<double>::infinity() : Cross(line.direction, line.point - q) / den;
}

}  // namespace

std::string ShaftEndOptions::Check() const {
  if (!(edge_tolerance_px > 0)) return "edge_tolerance_px must be positive";
  if (misses < 1 || max_steps < 1) return "misses and max_steps must be positive";
  return "";
}

std::optional<Eigen::Vector2d> FindShaftEndPx(const cv::Mat& image, const ShaftEdges& edges, const PartPoints& parts, int half_px, double min_step,
                                              const ShaftEndOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("shaft end: " + e);
  if (edges.side_px[0].size() < 2 || edges.side_px[1].size() < 2) return std::nullopt;
  const Eigen::Vector2d cs = parts.shaft - parts.joint;
  if (cs.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector2d u = cs.normalized(), n(-u.y(), u.x());
  const EdgeLine lines[2] = {FitEdgeLine(edges.side_px[0]), FitEdgeLine(edges.side_px[1])};
  // The walk starts on the centre line at the station nearest the joint.
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& side : edges.side_px)
    for (const auto& p : side) nearest = std::min(nearest, (p - parts.joint).dot(u));
  const Eigen::Vector2d on_axis = parts.joint + nearest * u;
  const double o0 = OffsetToLine(lines[0], on_axis, n), o1 = OffsetToLine(lines[1], on_axis, n);
  if (!std::isfinite(o0) || !std::isfinite(o1)) return std::nullopt;
  const Eigen::Vector2d start = on_axis + 0.5 * (o0 + o1) * n;
  std::optional<Eigen::Vector2d> end;
  int missed = 0;
  for (int k = 0; k < options.max_steps; ++k) {
    const Eigen::Vector2d q = start - static_cast<double>(k) * u;
    const auto at = ShaftProfileEdges(image, q, u, n, half_px, min_step);
    const bool on_lines = at && std::abs(at->x() - OffsetToLine(lines[0], q, n)) <= options.edge_tolerance_px &&
                          std::abs(at->y() - OffsetToLine(lines[1], q, n)) <= options.edge_tolerance_px;
    if (on_lines) {
      end = q, missed = 0;
    } else if (++missed >= options.misses) {
      break;
    }
  }
  if (!end || !options.rounded_end) return end;
  // A hemispherical end of the shaft's radius r leaves the lines by the tolerance e at sqrt(2 r e - e^2)
  // past where the cylinder ends.
  const double r = 0.5 * std::abs(o1 - o0), e = std::min(options.edge_tolerance_px, r);
  return *end + std::sqrt(2.0 * r * e - e * e) * u;
}

}  // namespace st::vision
