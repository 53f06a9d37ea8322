// Planar pose: accuracy on synthetic correspondences, the flat-target ambiguity, the motion prior,
// robustness to outliers and degenerate layouts.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <random>

#include "analytics/stats/summary.h"
#include "vision/geometry/ceiling_pose.h"
#include "vision/rig/rig.h"
#include "vision/trocar/cross_edges.h"
#include "vision/trocar/planar_pose.h"

using namespace st::vision;

namespace {

Eigen::Isometry3d CeilingCamera(const Eigen::Vector3d& centre, double yaw, double tilt_x, double tilt_y) {
  return LookingUpPose(centre, yaw, tilt_x, tilt_y);
}
double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return RotationErrorRad(a, b) * 180 / M_PI; }
double PositionErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return TranslationErrorMm(a, b); }

}  // namespace

namespace {

PinholeCamera StandardCamera() { return StandardTrocarCamera(); }

// Projects room points into the camera; keeps those inside the image, with Gaussian pixel noise.
std::vector<PlanarCorrespondence> Observe(const std::vector<Eigen::Vector3d>& room_points, const PinholeCamera& camera,
                                          const Eigen::Isometry3d& room_from_camera, double noise_px, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<PlanarCorrespondence> out;
  const Eigen::Isometry3d camera_from_room = room_from_camera.inverse();
  for (const auto& p : room_points) {
    const Eigen::Vector3d pc = camera_from_room * p;
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d px = camera.project(pc);
    if (px.x() < 0 || px.y() < 0 || px.x() > camera.width - 1 || px.y() > camera.height - 1) continue;
    out.push_back({p, px + Eigen::Vector2d(noise(rng), noise(rng))});
  }
  return out;
}

std::vector<Eigen::Vector3d> Grid(double half_w, double half_h, double step) {
  std::vector<Eigen::Vector3d> pts;
  for (double x = -half_w; x <= half_w + 1e-9; x += step)
    for (double y = -half_h; y <= half_h + 1e-9; y += step) pts.emplace_back(x, y, 0.0);
  return pts;
}

}  // namespace

TEST_CASE("planar pose is accurate from many ceiling points under the standard geometry", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  const auto poster = Grid(750, 600, 75);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> depth(1100, 1700), offset(-300, 300), yaw(-M_PI, M_PI), tilt(-0.35, 0.35);
  std::vector<double> rot_err, pos_err;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d truth = CeilingCamera({offset(rng), offset(rng), depth(rng)}, yaw(rng), tilt(rng), tilt(rng));
    const auto obs = Observe(poster, camera, truth, 0.15, rng);
    const TrocarPose pose = EstimatePlanarPose(obs, camera);
    REQUIRE(pose.status == PoseStatus::kOk);
    rot_err.push_back(RotationErrorDeg(pose.room_from_camera, truth));
    pos_err.push_back(PositionErrorMm(pose.room_from_camera, truth));
    CHECK(pose.rms_px < 0.4);
  }
  using st::analytics::Median;
  using st::analytics::Percentile;
  INFO("rotation median " << Median(rot_err) << " deg, position median " << Median(pos_err) << " mm");
  CHECK(Median(rot_err) < 0.02);
  CHECK(Percentile(rot_err, 95) < 0.1);
  CHECK(Median(pos_err) < 0.5);
  CHECK(Percentile(pos_err, 95) < 2.0);
}

TEST_CASE("the covariance reflects the spread of the estimate", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  const auto poster = Grid(750, 600, 75);
  const Eigen::Isometry3d truth = CeilingCamera({50, -80, 1400}, 0.7, 0.1, -0.15);
  std::mt19937 rng(5);
  std::vector<double> dx;
  double predicted_sd = 0;
  for (int i = 0; i < 100; ++i) {
    const TrocarPose pose = EstimatePlanarPose(Observe(poster, camera, truth, 0.3, rng), camera);
    REQUIRE(pose.valid());
    dx.push_back(pose.room_from_camera.translation().x() - truth.translation().x());
    predicted_sd += std::sqrt(pose.covariance(3, 3)) / 100.0;
  }
  const double measured_sd = st::analytics::StandardDeviation(dx);
  INFO("measured " << measured_sd << " mm, predicted " << predicted_sd << " mm");
  CHECK(predicted_sd > 0.6 * measured_sd);
  CHECK(predicted_sd < 1.6 * measured_sd);
}

TEST_CASE("a small flat target seen head-on exposes both solutions; a prior settles them", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  // Five points of one 160 mm cross, 1.6 m away: the classic two-fold ambiguity, where the tilt is
  // barely observable and two mirror poses fit almost equally well.
  const std::vector<Eigen::Vector3d> cross = {{-80, 0, 0}, {80, 0, 0}, {0, -80, 0}, {0, 80, 0}, {0, 0, 0}};
  const Eigen::Isometry3d truth = CeilingCamera({0, 0, 1600}, 0.3, 0.12, 0.05);
  std::mt19937 rng(9);
  int ambiguous = 0;
  for (int i = 0; i < 20; ++i) {
    const auto obs = Observe(cross, camera, truth, 0.2, rng);
    const TrocarPose pose = EstimatePlanarPose(obs, camera);
    REQUIRE(pose.valid());
    if (pose.status == PoseStatus::kAmbiguous) {
      ++ambiguous;
      REQUIRE(pose.alternative.has_value());
      // The two are separate minima, not one minimum reached twice.
      CHECK((RotationErrorDeg(pose.room_from_camera, *pose.alternative) > 1.0 ||
             PositionErrorMm(pose.room_from_camera, *pose.alternative) > 10.0));
    }
    MotionPrior prior;
    prior.predicted_room_from_camera = truth;
    const TrocarPose with_prior = EstimatePlanarPose(obs, camera, {}, prior);
    REQUIRE(with_prior.valid());
    CHECK(RotationErrorDeg(with_prior.room_from_camera, truth) < 4.0);  // within the prior's sigma
  }
  CHECK(ambiguous > 0);
}

TEST_CASE("a wrong prior does not hold the pose against the data", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  const auto poster = Grid(750, 600, 75);
  const Eigen::Isometry3d truth = CeilingCamera({120, 40, 1300}, -1.2, 0.2, 0.0);
  std::mt19937 rng(13);
  MotionPrior prior;
  prior.predicted_room_from_camera = CeilingCamera({170, 40, 1300}, -1.0, 0.2, 0.0);  // 50 mm, 11 deg away
  const TrocarPose pose = EstimatePlanarPose(Observe(poster, camera, truth, 0.15, rng), camera, {}, prior);
  REQUIRE(pose.status == PoseStatus::kOk);
  CHECK(RotationErrorDeg(pose.room_from_camera, truth) < 0.05);
  CHECK(PositionErrorMm(pose.room_from_camera, truth) < 1.0);
}

TEST_CASE("outliers are absorbed by the robust loss", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  const auto poster = Grid(750, 600, 75);
  const Eigen::Isometry3d truth = CeilingCamera({-60, 200, 1500}, 2.0, -0.1, 0.25);
  std::mt19937 rng(17);
  auto obs = Observe(poster, camera, truth, 0.15, rng);
  REQUIRE(obs.size() > 40);
  for (std::size_t i = 0; i < obs.size(); i += 10) obs[i].observed_px += Eigen::Vector2d(25, -18);  // 10 % wrong
  const TrocarPose pose = EstimatePlanarPose(obs, camera);
  REQUIRE(pose.valid());
  CHECK(RotationErrorDeg(pose.room_from_camera, truth) < 0.1);
  CHECK(PositionErrorMm(pose.room_from_camera, truth) < 2.0);
  CHECK(pose.inliers <= static_cast<int>(obs.size() - obs.size() / 10));
}

TEST_CASE("too few or collinear points give no pose, not a crash", "[vision][pose]") {
  const PinholeCamera camera = StandardCamera();
  const Eigen::Isometry3d truth = CeilingCamera({0, 0, 1400}, 0.0, 0.0, 0.0);
  std::mt19937 rng(1);
  const auto three = Observe({{0, 0, 0}, {100, 0, 0}, {0, 100, 0}}, camera, truth, 0.1, rng);
  CHECK(EstimatePlanarPose(three, camera).status == PoseStatus::kLost);
  const auto line = Observe({{0, 0, 0}, {100, 0, 0}, {200, 0, 0}, {300, 0, 0}, {-100, 0, 0}}, camera, truth, 0.1, rng);
  CHECK(EstimatePlanarPose(line, camera).status != PoseStatus::kOk);
  CHECK_THROWS_AS(EstimatePlanarPose({{{0, 0, 5}, {1, 1}}, {{1, 0, 0}, {2, 1}}, {{0, 1, 0}, {1, 2}}, {{1, 1, 0}, {2, 2}}}, camera),
                  std::invalid_argument);
}

namespace {

// Twelve silhouette corners of a plus-shaped cross centred at (x, y) on the ceiling: arm half-width w,
// arm reach L, counter-clockwise in room coordinates.
std::array<Eigen::Vector3d, 12> PlusCorners(double x, double y, double w, double L) {
  const double c[12][2] = {{L, -w}, {L, w}, {w, w}, {w, L}, {-w, L}, {-w, w}, {-L, w}, {-L, -w}, {-w, -w}, {-w, -L}, {w, -L}, {w, -w}};
  std::array<Eigen::Vector3d, 12> out;
  for (int k = 0; k < 12; ++k) out[static_cast<size_t>(k)] = Eigen::Vector3d(x + c[k][0], y + c[k][1], 0.0);
  return out;
}

}  // namespace

TEST_CASE("corner dilation moves each corner as the silhouette's edges move outwards", "[vision][pose][dilation]") {
  // A plus shape in pixels dilated by 1 px is the plus with w + 1 and L + 1.
  const auto a = PlusCorners(100, 80, 5, 20), b = PlusCorners(100, 80, 6, 21);
  std::array<Eigen::Vector2d, 12> px, grown;
  for (size_t k = 0; k < 12; ++k) px[k] = a[k].head<2>(), grown[k] = b[k].head<2>();
  for (const bool reversed : {false, true}) {
    std::array<Eigen::Vector2d, 12> in = px, want = grown;
    if (reversed) std::reverse(in.begin(), in.end()), std::reverse(want.begin(), want.end());
    const auto d = CornerDilation(in);
    for (size_t k = 0; k < 12; ++k) CHECK((in[k] + d[k][0] + d[k][1] - want[k]).norm() < 1e-9);
  }
}

TEST_CASE("a dilated print is not taken for perspective: the dilations are estimated", "[vision][pose][dilation]") {
  // Crosses whose four arms are seen 0.1 to 0.4 px larger all round by their colour (ink spread, a
  // blurred outline), from tilted cameras: with the dilations estimated the pose is as good as from an
  // exact print; without them, scale and tilt take them up.
  const PinholeCamera camera = StandardCamera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(1100, 1700), offset(-300, 300), yaw(-M_PI, M_PI), tilt(-0.35, 0.35);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> with_mm, without_mm, exact_mm;
  PlanarPoseOptions off;
  off.dilation_sigma_px = 0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Isometry3d truth = CeilingCamera({offset(rng), offset(rng), depth(rng)}, yaw(rng), tilt(rng), tilt(rng));
    const Eigen::Isometry3d camera_from_room = truth.inverse();
    std::vector<PlanarCorrespondence> obs;
    for (double x = -600; x <= 600; x += 300)
      for (double y = -450; y <= 450; y += 300) {
        const auto corners = PlusCorners(x, y, 12, 45);
        std::array<Eigen::Vector2d, 12> px;
        bool inside = true;
        for (size_t k = 0; k < 12; ++k) {
          px[k] = camera.project(camera_from_room * corners[k]);
          inside = inside && px[k].x() > 2 && px[k].y() > 2 && px[k].x() < camera.width - 3 && px[k].y() < camera.height - 3;
        }
        if (!inside) continue;
        const auto dilation = CornerDilation(px);
        const int group = static_cast<int>(obs.size() / 12);
        // Edge e's arm (as in the cross poster): arm k's end 3k, its side 3k + 1, arm k + 1's side 3k + 2.
        auto arm = [](int e) { return e % 3 == 2 ? (e / 3 + 1) % 4 : e / 3; };
        for (int k = 0; k < 12; ++k) {
          PlanarCorrespondence p{corners[static_cast<size_t>(k)], px[static_cast<size_t>(k)], group, dilation[static_cast<size_t>(k)], {arm((k + 11) % 12), arm(k)}};
          for (int j = 0; j < 2; ++j) p.observed_px += 0.1 * (1 + p.dilation_class[static_cast<size_t>(j)]) * p.dilation_px[static_cast<size_t>(j)];
          p.observed_px += Eigen::Vector2d(noise(rng), noise(rng));
          obs.push_back(p);
        }
      }
    if (obs.size() < 48) continue;
    std::vector<PlanarCorrespondence> exact = obs;  // the same noise on an exact print
    for (auto& p : exact)
      for (int j = 0; j < 2; ++j) p.observed_px -= 0.1 * (1 + p.dilation_class[static_cast<size_t>(j)]) * p.dilation_px[static_cast<size_t>(j)];
    const TrocarPose exact_pose = EstimatePlanarPose(exact, camera);
    REQUIRE(exact_pose.valid());
    exact_mm.push_back(PositionErrorMm(exact_pose.room_from_camera, truth));
    const TrocarPose with = EstimatePlanarPose(obs, camera);
    const TrocarPose without = EstimatePlanarPose(obs, camera, off);
    REQUIRE(with.valid());
    REQUIRE(without.valid());
    with_mm.push_back(PositionErrorMm(with.room_from_camera, truth));
    without_mm.push_back(PositionErrorMm(without.room_from_camera, truth));
  }
  REQUIRE(with_mm.size() >= 20);
  const double with_median = st::analytics::Median(with_mm), without_median = st::analytics::Median(without_mm);
  const double exact_median = st::analytics::Median(exact_mm);
  INFO("position error median, dilation estimated " << with_median << " mm, not estimated " << without_median
                                                    << " mm, exact print " << exact_median << " mm");
  CHECK(with_median < 1.1 * exact_median);  // the one more unknown costs next to nothing
  CHECK(without_median > 1.5 * with_median);
}
