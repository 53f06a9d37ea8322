#include "vision/trocar/cross_edges.h"

#include <Eigen/Dense>
#include <cmath>

namespace st::vision {

namespace {

// Bilinear brightness; the caller keeps (x, y) at least one pixel inside the image. Channels: 1 (the
// brightness itself) or 3 (BGR, whose min(B, G, R) is the brightness: sampling it here spares tracking
// mode a min-channel copy of every cross's region, of which the stations read a small part).
template <int Channels>
inline double Sample(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const std::uint8_t* r0 = image.ptr<std::uint8_t>(y0) + Channels * x0;
  const std::uint8_t* r1 = r0 + image.step[0];
  const auto at = [](const std::uint8_t* p) -> int {
    if constexpr (Channels == 1) return p[0];
    else return std::min(p[0], std::min(p[1], p[2]));
  };
  return (1 - fy) * ((1 - fx) * at(r0) + fx * at(r0 + Channels)) + fy * ((1 - fx) * at(r1) + fx * at(r1 + Channels));
}

struct Line {
  Eigen::Vector2d point, direction;  // direction unit
};

// Where along an edge station s of o.stations sits, as a fraction of the edge from its first corner.
double StationFraction(int s, const CrossEdgeOptions& o) {
  return o.corner_clearance + (1 - 2 * o.corner_clearance) * (o.stations == 1 ? 0.5 : s / (o.stations - 1.0));
}

}  // namespace

std::optional<std::array<Eigen::Vector2d, 12>> RefineCrossCorners(const cv::Mat& grey,
                                                                  const std::array<Eigen::Vector2d, 12>& v,
                                                                  const CrossEdgeOptions& o) {
  CV_Assert(grey.type() == CV_8UC1 || grey.type() == CV_8UC3);
  const bool bgr = grey.type() == CV_8UC3;
  // Orientation: the outward normal of edge (a -> b) is its direction turned away from the polygon.
  double area2 = 0;
  for (int i = 0; i < 12; ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % 12];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double outward_sign = area2 > 0 ? 1.0 : -1.0;
  const double margin = o.search_px + 2.0;
  for (const auto& p : v)
    if (p.x() < margin || p.y() < margin || p.x() > grey.cols - 1 - margin || p.y() > grey.rows - 1 - margin)
      return std::nullopt;

  constexpr double kStep = 0.5;  // sampling step along the normal, pixels
  const int half = static_cast<int>(std::ceil(o.search_px / kStep));
  std::array<Line, 12> lines;
  std::vector<double> profile(2 * half + 3);
  std::vector<Eigen::Vector2d> points;
  for (int e = 0; e < 12; ++e) {
    const Eigen::Vector2d a = v[e], b = v[(e + 1) % 12];
    const double length = (b - a).norm();
    if (length < 3.0) return std::nullopt;
    const Eigen::Vector2d d = (b - a) / length;
    // For counter-clockwise vertices (positive area in these coordinates) the outside is on the right.
    const Eigen::Vector2d outward = outward_sign * Eigen::Vector2d(d.y(), -d.x());
    points.clear();
    for (int s = 0; s < o.stations; ++s) {
      const Eigen::Vector2d c = a + StationFraction(s, o) * length * d;
      // Profile from outside (paper) to inside (outline), one sample beyond each end for the derivative.
      for (int k = -half - 1; k <= half + 1; ++k) {
        const Eigen::Vector2d p = c - (k * kStep) * outward;
        profile[k + half + 1] = bgr ? Sample<3>(grey, p.x(), p.y()) : Sample<1>(grey, p.x(), p.y());
      }
      // Strongest fall in brightness going inwards.
      int best = -1;
      double best_drop = 0;
      for (int k = 1; k + 1 < static_cast<int>(profile.size()); ++k) {
        const double drop = profile[k - 1] - profile[k + 1];
        if (drop > best_drop) {
          best_drop = drop;
          best = k;
        }
      }
      if (best < 2 || best + 2 >= static_cast<int>(profile.size())) continue;  // at the window's end: not found
      if (profile[0] - profile[profile.size() - 1] < o.min_contrast && best_drop < o.min_contrast) continue;
      // Edge position: the centroid of the brightness drop over a window about its strongest point. For
      // a step blurred by any symmetric kernel the centroid is the step, whatever the edge's phase on the
      // pixel grid; a three-sample peak fit is not, and its phase error along a near-axis-aligned edge
      // turned into line-angle errors of a degree or two (corners ~0.3 px off on ideal images).
      const int m = static_cast<int>(std::lround(o.centroid_half_width_px / kStep));
      double sum = 0, moment = 0;
      for (int k = std::max(1, best - m); k <= std::min(static_cast<int>(profile.size()) - 2, best + m); ++k) {
        const double drop = std::max(0.0, profile[k - 1] - profile[k + 1]);
        sum += drop;
        moment += drop * k;
      }
      const double k_edge = moment / sum - half - 1;
      points.push_back(c - (k_edge * kStep) * outward);
    }
    if (static_cast<int>(points.size()) < o.min_stations) return std::nullopt;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    const Eigen::Vector2d direction = eig.eigenvectors().col(1);
    const double rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / static_cast<double>(points.size()));
    // An edge more than ~18 degrees off its expected direction is something else (an occluder's edge).
    if (rms > o.max_fit_rms_px || std::abs(direction.dot(d)) < 0.95) return std::nullopt;
    lines[e] = {mean, direction};
  }
  std::array<Eigen::Vector2d, 12> out;
  for (int i = 0; i < 12; ++i) {
    // Corner i is where edge i-1 (ending at it) meets edge i (starting at it).
    const Line& l1 = lines[(i + 11) % 12];
    const Line& l2 = lines[i];
    Eigen::Matrix2d A;
    A << l1.direction, -l2.direction;
    if (std::abs(A.determinant()) < 0.2) return std::nullopt;  // nearly parallel: not a cross corner
    const Eigen::Vector2d t = A.colPivHouseholderQr().solve(l2.point - l1.point);
    out[i] = l1.point + t(0) * l1.direction;
    if ((out[i] - v[i]).norm() > o.search_px + 1.0) return std::nullopt;
  }
  return out;
}

std::array<std::array<Eigen::Vector2d, 2>, 12> CornerDilation(const std::array<Eigen::Vector2d, 12>& corners) {
  double area2 = 0;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector2d& a = corners[static_cast<size_t>(k)];
    const Eigen::Vector2d& b = corners[static_cast<size_t>((k + 1) % 12)];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double outward_sign = area2 > 0 ? 1.0 : -1.0;  // outside on the right of counter-clockwise edges
  auto normal = [&](int from) {
    const Eigen::Vector2d d = (corners[static_cast<size_t>((from + 1) % 12)] - corners[static_cast<size_t>(from)]).normalized();
    return Eigen::Vector2d(outward_sign * d.y(), -outward_sign * d.x());
  };
  std::array<std::array<Eigen::Vector2d, 2>, 12> out;
  for (int k = 0; k < 12; ++k) {
    Eigen::Matrix2d n;
    n.row(0) = normal((k + 11) % 12).transpose();
    n.row(1) = normal(k).transpose();
    const bool ok = std::abs(n.determinant()) > 0.2;
    const Eigen::Matrix2d inverse = ok ? Eigen::Matrix2d(n.inverse()) : Eigen::Matrix2d::Zero();
    out[static_cast<size_t>(k)] = {inverse.col(0), inverse.col(1)};
  }
  return out;
}

std::array<Eigen::Vector2d, 12> EdgeBowBias(const std::array<Eigen::Vector2d, 12>& corners, const std::array<double, 12>& sagitta_px,
                                            const CrossEdgeOptions& o) {
  double mean_bow = 0;
  for (int s = 0; s < o.stations; ++s) {
    const double f = StationFraction(s, o);
    mean_bow += 4 * f * (1 - f) / o.stations;
  }
  const auto dilation = CornerDilation(corners);
  std::array<Eigen::Vector2d, 12> out;
  for (int k = 0; k < 12; ++k) {
    const auto& b = dilation[static_cast<size_t>(k)];
    out[static_cast<size_t>(k)] = mean_bow * (sagitta_px[static_cast<size_t>((k + 11) % 12)] * b[0] + sagitta_px[static_cast<size_t>(k)] * b[1]);
  }
  return out;
}

}  // namespace st::vision
