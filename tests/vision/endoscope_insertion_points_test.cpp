// Two instruments pivoting about their own ports, their 3D axes as noisy as the monocular tracker's, each
// lost and found again under a new track id: the insertion points tell them apart and give each found-again
// track its instrument's point back; a third instrument through neither port gets a point of its own.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vision/endoscope/insertion_points.h"

using namespace st::vision;

namespace {

// An axis through `port`, turned about it by up to 15 degrees, shifted off it by the tracker's error.
Line3d NoisyAxis(const Eigen::Vector3d& port, const Eigen::Vector3d& mean_dir, double t_s, double phase, std::mt19937& rng) {
  std::normal_distribution<double> off_mm(0.0, 1.5), angle(0.0, 0.5 * M_PI / 180.0);
  const Eigen::Vector3d dir = (Eigen::AngleAxisd(0.26 * std::sin(0.7 * t_s + phase), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.2 * std::cos(0.5 * t_s + phase), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) * mean_dir)
                                  .normalized();
  Line3d line;
  line.point = port + 40.0 * dir + Eigen::Vector3d(off_mm(rng), off_mm(rng), off_mm(rng));  // a point near the tip side
  line.dir = dir;
  return line;
}

}  // namespace

TEST_CASE("insertion points tell instruments apart and recognise one found again", "[vision][endoscope]") {
  // Ports in the laparoscope's camera frame, mm: beside and behind the view, 90 mm apart.
  const Eigen::Vector3d port_a(-60, -50, 20), port_b(30, -60, 10), port_c(0, 80, 30);
  const Eigen::Vector3d towards_handle_a = (port_a - Eigen::Vector3d(0, 0, 100)).normalized();
  const Eigen::Vector3d towards_handle_b = (port_b - Eigen::Vector3d(10, 0, 110)).normalized();
  const Eigen::Vector3d towards_handle_c = (port_c - Eigen::Vector3d(0, 10, 90)).normalized();
  InsertionPoints points;
  std::mt19937 rng(17);
  int id_a = -1, id_b = -1;
  for (int f = 0; f < 300; ++f) {  // 10 s at 30 Hz; A is track 1 then 5, B is track 2 then 7
    const double t = f / 30.0;
    const int a = points.Assign(f < 150 ? 1 : 5, NoisyAxis(port_a, towards_handle_a, t, 0.0, rng));
    const int b = points.Assign(f < 180 ? 2 : 7, NoisyAxis(port_b, towards_handle_b, t, 1.3, rng));
    if (f == 149) {
      id_a = a;
      id_b = b;
      REQUIRE(id_a >= 0);
      REQUIRE(id_b >= 0);
      CHECK(id_a != id_b);
    }
    if (f >= 150) CHECK(a == id_a);  // found again under a new id: the same port
    if (f >= 180) CHECK(b == id_b);
  }
  REQUIRE(points.points().size() == 2);
  // 1.5 mm of axis noise over hundreds of turning axes: the port within a few millimetres.
  CHECK((points.points()[static_cast<std::size_t>(id_a)] - port_a).norm() < 3.0);
  CHECK((points.points()[static_cast<std::size_t>(id_b)] - port_b).norm() < 3.0);

  int id_c = -1;
  for (int f = 0; f < 60; ++f) id_c = points.Assign(9, NoisyAxis(port_c, towards_handle_c, f / 30.0, 0.4, rng));
  CHECK(id_c == 2);  // neither A's port nor B's: a third
  CHECK((points.points()[2] - port_c).norm() < 5.0);
}

TEST_CASE("an instrument that has not turned yet has no insertion point, and bad input is refused", "[vision][endoscope]") {
  InsertionPoints points;
  Line3d still;
  still.point = Eigen::Vector3d(0, 0, 80);
  still.dir = Eigen::Vector3d(0.3, -0.5, -0.8);
  for (int f = 0; f < 60; ++f) CHECK(points.Assign(1, still) == -1);
  CHECK(points.points().empty());
  Line3d broken = still;
  broken.dir = Eigen::Vector3d::Zero();
  CHECK_THROWS_AS(points.Assign(2, broken), std::invalid_argument);
  InsertionPointOptions bad;
  bad.gate_mm = 0;
  CHECK_THROWS_AS(InsertionPoints(bad), std::invalid_argument);
}
