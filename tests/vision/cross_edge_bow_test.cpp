// EdgeBowBias (cross_edges.h): where straight lines fitted to the stations of bowed edges put the corners.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <array>

#include "vision/trocar/cross_edges.h"

using namespace st::vision;

TEST_CASE("the bow bias is where straight lines fitted to bowed edges' stations meet", "[vision][cross][bow]") {
  // A plus shape, counter-clockwise, each edge bowed outwards by its own sagitta.
  const double w = 6, L = 22;
  const double c[12][2] = {{L, -w}, {L, w}, {w, w}, {w, L}, {-w, L}, {-w, w}, {-L, w}, {-L, -w}, {-w, -w}, {-w, -L}, {w, -L}, {w, -w}};
  std::array<Eigen::Vector2d, 12> corners;
  for (int k = 0; k < 12; ++k) corners[static_cast<size_t>(k)] = Eigen::Vector2d(200 + c[k][0], 150 + c[k][1]);
  std::array<double, 12> sagitta;
  for (int e = 0; e < 12; ++e) sagitta[static_cast<size_t>(e)] = 0.02 * (e % 5) - 0.03;
  const CrossEdgeOptions options;
  // The stations RefineCrossCorners takes, on the bowed edges, and total-least-squares lines through them.
  std::array<Eigen::Vector2d, 12> point, direction;
  for (int e = 0; e < 12; ++e) {
    const Eigen::Vector2d a = corners[static_cast<size_t>(e)], b = corners[static_cast<size_t>((e + 1) % 12)];
    const Eigen::Vector2d d = (b - a).normalized(), outward(d.y(), -d.x());  // counter-clockwise: outside on the right
    std::vector<Eigen::Vector2d> stations;
    for (int s = 0; s < options.stations; ++s) {
      const double f = options.corner_clearance + (1 - 2 * options.corner_clearance) * s / (options.stations - 1.0);
      stations.push_back(a + f * (b - a) + sagitta[static_cast<size_t>(e)] * 4 * f * (1 - f) * outward);
    }
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : stations) mean += p / static_cast<double>(stations.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : stations) scatter += (p - mean) * (p - mean).transpose();
    point[static_cast<size_t>(e)] = mean;
    direction[static_cast<size_t>(e)] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
  }
  const auto bias = EdgeBowBias(corners, sagitta, options);
  for (int k = 0; k < 12; ++k) {
    const size_t i = static_cast<size_t>((k + 11) % 12), j = static_cast<size_t>(k);
    Eigen::Matrix2d A;
    A << direction[i], -direction[j];
    const Eigen::Vector2d t = A.colPivHouseholderQr().solve(point[j] - point[i]);
    const Eigen::Vector2d fitted = point[i] + t(0) * direction[i];
    INFO("corner " << k);
    CHECK((fitted - corners[j] - bias[j]).norm() < 1e-9);
  }
}
