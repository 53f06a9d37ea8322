// The 3D geometry of the endoscope trackers on constructed projections (no image): the tangent planes of a
// shaft's borders give its axis, the tip ray meets it at the tip, two rays triangulate, and the
// empirical depth-disparity models fit their data with Ceres.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "vision/endoscope/shaft_drawing.h"
#include "vision/endoscope/shaft_pose_3d.h"
#include "vision/endoscope/stereo_depth.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;

PinholeCamera Scope() { return PinholeCamera::FromFieldOfView(720, 576, 70.0 * kPi / 180.0); }

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

}  // namespace

TEST_CASE("tangent planes of exact borders give the shaft axis and tip", "[vision][endoscope][geometry]") {
  const PinholeCamera camera = Scope();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> depth(50.0, 150.0), lateral(-20.0, 20.0), tilt(-0.8, 0.8);
  for (int i = 0; i < 50; ++i) {
    DrawnShaft shaft;
    shaft.tip_in_camera_mm = Eigen::Vector3d(lateral(rng), lateral(rng), depth(rng));
    shaft.dir_to_handle = Eigen::Vector3d(std::cos(tilt(rng) * 4), std::sin(tilt(rng) * 4), tilt(rng)).normalized();
    std::array<ImageLine, 2> borders;
    REQUIRE(ShaftSilhouette(camera, shaft, borders));
    const Eigen::Vector2d tip_px = camera.project(shaft.tip_in_camera_mm);
    const Eigen::Vector2d inside = 0.5 * (borders[0].point_px + borders[1].point_px);
    const Eigen::Vector2d handle_px = camera.project(Eigen::Vector3d(shaft.tip_in_camera_mm + 10 * shaft.dir_to_handle));
    const auto pose = ShaftPoseFromBorders(camera, borders[0], borders[1], inside, handle_px - tip_px, tip_px, shaft.radius_mm);
    REQUIRE(pose);
    CHECK(AngleDeg(pose->axis_dir_in_camera, shaft.dir_to_handle) < 1e-3);
    CHECK((pose->tip_in_camera_mm - shaft.tip_in_camera_mm).norm() < 1e-3);
  }
}

TEST_CASE("a shaft seen end-on has no axis from its borders", "[vision][endoscope][geometry]") {
  const PinholeCamera camera = Scope();
  ImageLine a, b;
  a.point_px = Eigen::Vector2d(300, 200);
  a.dir = Eigen::Vector2d(1, 0);
  b = a;  // identical borders: the planes coincide
  CHECK_FALSE(ShaftPoseFromBorders(camera, a, b, Eigen::Vector2d(300, 210), Eigen::Vector2d(1, 0), Eigen::Vector2d(300, 205), 2.5));
}

TEST_CASE("two rays of a 5 mm stereo pair triangulate the tip", "[vision][endoscope][stereo]") {
  StereoCamera stereo;
  stereo.left = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  stereo.right = stereo.left;
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0, 0);
  for (double z : {40.0, 80.0, 150.0}) {
    const Eigen::Vector3d p(7.0, -4.0, z);
    const auto q = TriangulateMidpoint(stereo, stereo.left.project(p), stereo.right.project(Eigen::Vector3d(stereo.right_from_left * p)));
    REQUIRE(q);
    CHECK((*q - p).norm() < 1e-6);
  }
}

TEST_CASE("the empirical depth models fit calibration data", "[vision][endoscope][stereo]") {
  const int width = 640, height = 480;
  const double fb = 457.0 * 5.0;  // f (px) x baseline (mm)
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0, width), uy(0, height), uz(40.0, 200.0);
  std::normal_distribution<double> noise(0.0, 0.05);  // px of disparity
  std::vector<DepthSample> pinhole;
  for (int i = 0; i < 200; ++i) {
    const double z = uz(rng);
    pinhole.push_back({Eigen::Vector2d(ux(rng), uy(rng)), fb / z + noise(rng), z});
  }
  SECTION("the power model recovers the pinhole relation") {
    const auto model = FitDepthModel(DepthModelKind::kPower, pinhole, width, height, fb);
    REQUIRE(model);
    CHECK(model->a[1] == Approx(-1.0).margin(0.02));
    CHECK(model->rms_mm < 2.0);
    CHECK(*model->depth_mm(Eigen::Vector2d(320, 240), fb / 100.0) == Approx(100.0).margin(1.0));
  }
  SECTION("the exponential offset-disparity model fits its own form with a position-dependent offset") {
    std::vector<DepthSample> samples;
    for (int i = 0; i < 300; ++i) {
      const double x = ux(rng), y = uy(rng), d = std::uniform_real_distribution<double>(10, 50)(rng);
      const double xn = x / width, yn = y / height;
      const double offset = 2.0 * xn - 1.0 * yn + 0.5 * xn * yn;  // lens-dependent disparity offset
      samples.push_back({Eigen::Vector2d(x, y), d, 400.0 * std::exp(-0.04 * (d - offset))});
    }
    const auto model = FitDepthModel(DepthModelKind::kExponential, samples, width, height, 0.0);
    REQUIRE(model);
    CHECK(model->rms_mm < 0.05);
    CHECK(model->c[1] == Approx(-0.04).margin(1e-3));
  }
  SECTION("too few samples are refused") {
    CHECK_THROWS_AS(FitDepthModel(DepthModelKind::kExponential, {pinhole.begin(), pinhole.begin() + 5}, width, height, fb),
                    std::invalid_argument);
  }
}
