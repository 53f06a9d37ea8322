#include "analytics/metrics/plane_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace st::analytics {

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::vector<Eigen::Vector2d> MonotoneChain(std::vector<Eigen::Vector2d> p) {
  if (p.size() < 3) return p;
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  return hull;
}

}  // namespace

double ConvexHullAreaXY(const std::vector<const Eigen::Matrix3Xd*>& paths) {
  // Extreme points along x, y, x+y, x-y: every point strictly inside their octagon is inside the hull.
  const std::array<Eigen::Vector2d, 4> dirs = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1),
                                               Eigen::Vector2d(1, -1)};
  std::array<Eigen::Vector2d, 8> ext{};
  std::array<double, 8> best{};
  best.fill(-INFINITY);
  std::size_t count = 0;
  for (const auto* path : paths)
    for (Eigen::Index i = 0; i < path->cols(); ++i, ++count) {
      const Eigen::Vector2d p = path->col(i).head<2>();
      for (std::size_t d = 0; d < 4; ++d) {
        const double v = dirs[d].dot(p);
        if (v > best[2 * d]) best[2 * d] = v, ext[2 * d] = p;
        if (-v > best[2 * d + 1]) best[2 * d + 1] = -v, ext[2 * d + 1] = p;
      }
    }
  if (count < 3) return 0.0;
  const std::vector<Eigen::Vector2d> octagon = MonotoneChain(std::vector<Eigen::Vector2d>(ext.begin(), ext.end()));
  std::vector<Eigen::Vector2d> kept(ext.begin(), ext.end());
  for (const auto* path : paths)
    for (Eigen::Index i = 0; i < path->cols(); ++i) {
      const Eigen::Vector2d p = path->col(i).head<2>();
      bool inside = octagon.size() >= 3;
      for (std::size_t k = 0; k < octagon.size() && inside; ++k) inside = Cross(octagon[k], octagon[(k + 1) % octagon.size()], p) > 0;
      if (!inside) kept.push_back(p);
    }
  const std::vector<Eigen::Vector2d> hull = MonotoneChain(kept);
  double area2 = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  return std::fabs(area2) / 2;
}

double ConvexHullAreaXY(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) m.col(static_cast<Eigen::Index>(i)) << points[i], 0.0;
  return ConvexHullAreaXY(std::vector<const Eigen::Matrix3Xd*>{&m});
}

}  // namespace st::analytics
