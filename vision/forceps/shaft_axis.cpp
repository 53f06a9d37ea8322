#include "vision/forceps/shaft_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace st::vision {
namespace {

// Total least-squares image line through points; drops the worst point while it lies beyond max_px.
void KeepLineInliers(std::vector<Eigen::Vector2d>& points, double max_px, int min_points) {
  while (static_cast<int>(points.size()) >= min_points) {
    const EdgeLine line = FitEdgeLine(points);
    const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
    size_t worst = 0;
    double worst_d = -1;
    for (size_t k = 0; k < points.size(); ++k) {
      const double d = std::abs((points[k] - line.point).dot(normal));
      if (d > worst_d) worst_d = d, worst = k;
    }
    if (worst_d <= max_px) return;
    points.erase(points.begin() + static_cast<std::ptrdiff_t>(worst));
  }
}

}  // namespace

std::optional<double> ProfileSample(const cv::Mat& image, const Eigen::Vector2d& p) {
  const bool colour = image.channels() == 3;
  return BilinearSample(image, p, [&](int u, int v) {
    if (!colour) return static_cast<double>(image.at<uchar>(v, u));
    const cv::Vec3b c = image.at<cv::Vec3b>(v, u);
    return static_cast<double>(c[2]) - static_cast<double>(c[1]);
  });
}

EdgeLine FitEdgeLine(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(std::max<size_t>(1, points.size()));
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  return {mean, eig.eigenvectors().col(1)};
}

std::string ShaftAxisOptions::Check() const {
  if (!(shaft_radius_mm > 0.2)) return "shaft_radius_mm must exceed 0.2";
  if (!(max_half_width_px > 3)) return "max_half_width_px must exceed 3";
  if (!(first_station_jaws > 0 && last_station_jaws > first_station_jaws && station_step_jaws > 0)) return "stations must be positive and increasing";
  if (!(clevis_jaws >= 0 && clevis_jaws < 3)) return "clevis_jaws must be in [0, 3)";
  if (!(min_jaw_px > 0 && min_step > 0 && max_edge_residual_px > 0)) return "min_jaw_px, min_step and max_edge_residual_px must be positive";
  if (min_stations < 2 || !(min_span_px >= 0)) return "min_stations must be at least 2 and min_span_px not negative";
  return "";
}

std::optional<Eigen::Vector2d> ShaftProfileEdges(const cv::Mat& image, const Eigen::Vector2d& q, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
                                                 int half, double min_step) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8U)) throw std::invalid_argument("shaft edges: the image must be 8-bit BGR or grey");
  // The profile runs from q outwards on each side until it leaves the image: [lo, hi] around 0.
  std::vector<double> profile(static_cast<size_t>(2 * half + 1));
  const auto sample = [&](int o) -> std::optional<double> {
    double s = 0;
    for (int a = -1; a <= 1; ++a) {
      const auto v = ProfileSample(image, q + o * n + 2.0 * a * u);
      if (!v) return std::nullopt;
      s += *v;
    }
    return s / 3.0;
  };
  int lo = 1, hi = -1;
  for (int o = 0; o >= -half; --o) {
    const auto v = sample(o);
    if (!v) break;
    profile[static_cast<size_t>(o + half)] = *v, lo = o;
  }
  for (int o = 0; o <= half; ++o) {
    const auto v = sample(o);
    if (!v) break;
    profile[static_cast<size_t>(o + half)] = *v, hi = o;
  }
  if (lo > 0 || hi < 0) return std::nullopt;
  std::vector<double> step(profile.size(), 0.0);
  for (int o = lo + 1; o < hi; ++o)
    step[static_cast<size_t>(o + half)] = std::abs(profile[static_cast<size_t>(o + half + 1)] - profile[static_cast<size_t>(o + half - 1)]);
  double best[2] = {0, 0}, at[2] = {0, 0};
  // An edge lies at least 3 px inside a cut end, so that what lies beyond it was seen.
  const int first = lo == -half ? -half + 2 : lo + 3, last = hi == half ? half - 2 : hi - 3;
  for (int o = first; o <= last; ++o) {
    const double g = step[static_cast<size_t>(o + half)];
    const int side = o < 0 ? 0 : 1;
    if (std::abs(o) < 2 || g <= best[side]) continue;
    // Parabolic peak of the step for sub-pixel edges.
    const double gm = step[static_cast<size_t>(o + half - 1)], gp = step[static_cast<size_t>(o + half + 1)];
    const double den = gm - 2 * g + gp;
    best[side] = g;
    at[side] = o + (den < -1e-9 ? 0.5 * (gm - gp) / den : 0.0);
  }
  if (best[0] <= min_step || best[1] <= min_step) return std::nullopt;
  // On a cut side the shaft's own edge may lie beyond the border and the strongest step within be texture:
  // it must be at least half as strong as the other side's (the shaft meets the same tissue on both).
  if ((lo > -half && best[0] < 0.5 * best[1]) || (hi < half && best[1] < 0.5 * best[0])) return std::nullopt;
  return Eigen::Vector2d(at[0], at[1]);
}

std::optional<ShaftEdges> FindShaftEdges(const cv::Mat& image, const PartPoints& parts, const ShaftAxisOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("shaft axis: " + e);
  const Eigen::Vector2d cs = parts.shaft - parts.joint;
  if (cs.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector2d u = cs.normalized(), n(-u.y(), u.x());
  const double jaw = std::max({options.min_jaw_px, (parts.left - parts.joint).norm(), (parts.right - parts.joint).norm()});
  const int half = static_cast<int>(options.max_half_width_px);
  ShaftEdges edges;
  bool first = true;
  for (double along = options.first_station_jaws; along <= options.last_station_jaws + 1e-9; along += options.station_step_jaws) {
    const Eigen::Vector2d q = parts.joint + (along + options.clevis_jaws) * jaw * u;
    const auto at = ShaftProfileEdges(image, q, u, n, half, options.min_step);
    if (!at) continue;
    edges.side_px[0].push_back(q + at->x() * n);
    edges.side_px[1].push_back(q + at->y() * n);
    if (first) edges.width_px = at->y() - at->x(), edges.width_at_px = q + 0.5 * (at->x() + at->y()) * n, first = false;
  }
  for (auto& side : edges.side_px) {
    KeepLineInliers(side, options.max_edge_residual_px, options.min_stations);
    if (static_cast<int>(side.size()) < options.min_stations) return std::nullopt;
    double lo = 1e300, hi = -1e300;
    for (const auto& p : side) lo = std::min(lo, (p - parts.joint).dot(u)), hi = std::max(hi, (p - parts.joint).dot(u));
    if (hi - lo < options.min_span_px) return std::nullopt;
  }
  return edges;
}

std::optional<ShaftAxis> MeasureShaftAxis(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts, const ShaftAxisOptions& options) {
  auto edges = FindShaftEdges(image, parts, options);
  if (!edges) return std::nullopt;
  ShaftAxis axis;
  const Eigen::Vector3d inside = camera.ray(edges->width_at_px);
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const auto& p : edges->side_px[k]) {
      const Eigen::Vector3d r = camera.ray(p);
      m += r * r.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
    Eigen::Vector3d nk = eig.eigenvectors().col(0).normalized();
    if (nk.dot(inside) < 0) nk = -nk;
    axis.normal_in_camera[k] = nk;
  }
  const Eigen::Vector3d &n1 = axis.normal_in_camera[0], &n2 = axis.normal_in_camera[1];
  const double den = 1.0 + n1.dot(n2);
  Eigen::Vector3d a = n1.cross(n2);
  if (den < 1e-9 || a.norm() < 1e-9) return std::nullopt;
  a.normalize();
  axis.point_in_camera = options.shaft_radius_mm * (n1 + n2) / den;
  if (axis.point_in_camera.z() < 1) return std::nullopt;
  // The sign that runs from the joint towards the shaft in the image.
  const Eigen::Vector2d u = (parts.shaft - parts.joint).normalized();
  const Eigen::Vector3d near = axis.point_in_camera - 0.5 * a, far = axis.point_in_camera + 0.5 * a;
  if (near.z() > 0.5 && far.z() > 0.5 && (camera.project(far) - camera.project(near)).dot(u) < 0) a = -a;
  axis.axis_in_camera = a;
  axis.edges = std::move(*edges);
  return axis;
}

// Minimise |X0 + s a - q ray| over s, q.
Eigen::Vector3d AxisPointNearestRay(const ShaftAxis& axis, const Eigen::Vector3d& ray) {
  const Eigen::Vector3d &a = axis.axis_in_camera, &X0 = axis.point_in_camera;
  const double b = a.dot(ray), den = 1.0 - b * b;
  return X0 + (den > 1e-9 ? (b * X0.dot(ray) - X0.dot(a)) / den : 0.0) * a;
}

std::optional<Eigen::Vector3d> TangentPlaneNormal(const Eigen::Vector3d& J, const Eigen::Vector3d& a, double r, const Eigen::Vector3d& side) {
  const Eigen::Vector3d perp = J - J.dot(a) * a;
  const double d = perp.norm();
  if (d <= r) return std::nullopt;
  const Eigen::Vector3d e1 = perp / d, e2 = a.cross(e1);
  const double c = r / d, s = std::sqrt(1.0 - c * c);
  const Eigen::Vector3d plus = c * e1 + s * e2, minus = c * e1 - s * e2;
  return plus.dot(side) >= minus.dot(side) ? plus : minus;
}

}  // namespace st::vision
