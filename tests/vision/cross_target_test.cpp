// The cross target on rendered ceilings under the trocar issue's standard conditions: identification,
// corner accuracy, and the pose accuracy of full detection and of tracking mode.
#include <catch2/catch.hpp>

#include "analytics/stats/summary.h"
#include "vision/geometry/ceiling_pose.h"
#include "vision/standard_ceiling.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

using namespace st::vision;
using st::analytics::Median;
using st::analytics::Percentile;

TEST_CASE("full detection names every cross it finds correctly and finds nearly all visible ones", "[vision][cross]") {
  const auto& ceiling = st::testing::Ceiling();
  const CrossTarget target(ceiling.map);
  std::mt19937 rng(21);
  int visible = 0, found = 0, wrong = 0, bad_corners = 0;
  std::vector<double> corner_err;
  for (int i = 0; i < 20; ++i) {
    const TrocarFrame frame = ceiling.renderer->Render(StandardFrameSpec(RandomStandardPose(rng), rng));
    for (const auto& c : frame.crosses) visible += c.visible_points == kCrossFeatureCount;
    const Eigen::Isometry3d camera_from_room = frame.room_from_camera.inverse();
    for (const auto& d : target.DetectCrosses(frame.image, ceiling.camera)) {
      ++found;
      double mean = 0;
      for (int k = 0; k < 12; ++k) {
        const Eigen::Vector2d truth = ceiling.camera.project(camera_from_room * target.silhouette(d.cross_id)[k]);
        const double e = (truth - d.corners_px[k]).norm();
        mean += e / 12;
        bad_corners += e > 3.0;
        corner_err.push_back(e);
      }
      if (mean > 10.0) ++wrong;  // a misnamed cross or a misordered arm puts its corners tens of pixels off
    }
  }
  INFO("visible " << visible << ", found " << found << ", wrong " << wrong << ", bad corners " << bad_corners << ", corner error median "
                  << Median(corner_err) << " px, p95 " << Percentile(corner_err, 95));
  CHECK(wrong == 0);
  CHECK(bad_corners <= 0.01 * 12 * found);  // an occluder grazing a cross may spoil a corner, rarely
  CHECK(found >= 0.9 * visible);
  CHECK(Median(corner_err) < 0.25);
}

TEST_CASE("tracking mode meets the trocar issue's accuracy under standard conditions", "[vision][cross]") {
  const auto& ceiling = st::testing::Ceiling();
  const CrossTarget target(ceiling.map);
  std::mt19937 rng(5);
  std::vector<double> rot_deg, pos_mm;
  int frames = 0, valid = 0;
  for (int trajectory = 0; trajectory < 4; ++trajectory) {
    TrocarTracker tracker(target, ceiling.camera);
    const Eigen::Isometry3d start = RandomStandardPose(rng);
    for (int f = 0; f < 60; ++f, ++frames) {
      // A trocar pivoting and drifting at a few degrees per second.
      const double s = f / 30.0;
      Eigen::Isometry3d pose = start;
      pose.linear() = start.linear() * Eigen::AngleAxisd(0.15 * std::sin(1.3 * s), Eigen::Vector3d::UnitX()) *
                      Eigen::AngleAxisd(0.1 * std::sin(0.9 * s), Eigen::Vector3d::UnitY());
      pose.translation() += Eigen::Vector3d(30 * std::sin(0.7 * s), 20 * std::cos(1.1 * s), 0);
      const TrocarFrame frame = ceiling.renderer->Render(StandardFrameSpec(pose, rng));
      const TrackedFrame tracked = tracker.Track(frame.image, static_cast<std::int64_t>(f * 1e6 / 30));
      if (!tracked.pose.settled()) continue;
      ++valid;
      rot_deg.push_back(RotationErrorRad(tracked.pose.room_from_camera, frame.room_from_camera) * 180 / M_PI);
      pos_mm.push_back(TranslationErrorMm(tracked.pose.room_from_camera, frame.room_from_camera));
    }
  }
  INFO("valid " << valid << "/" << frames << ", rotation median " << Median(rot_deg) << " deg p95 "
                << Percentile(rot_deg, 95) << ", position median " << Median(pos_mm) << " mm p95 " << Percentile(pos_mm, 95));
  CHECK(valid >= 0.99 * frames);
  CHECK(Median(rot_deg) <= 0.02);
  CHECK(Percentile(rot_deg, 95) <= 0.10);
  CHECK(Percentile(rot_deg, 100) <= 2.0);  // no flips
  CHECK(Median(pos_mm) <= 0.5);
  CHECK(Percentile(pos_mm, 95) <= 2.0);
}

TEST_CASE("tracking with only two crosses visible meets the obstruction requirement", "[vision][cross]") {
  // The published 80 %-obstruction condition: every frame shows two whole crosses, a different pair each
  // frame; one frame alone fixes the tilt against the sideways move poorly, the filter must carry it.
  const auto& ceiling = st::testing::Ceiling();
  const CrossTarget target(ceiling.map);
  std::mt19937 rng(8);
  const auto path = StandardTrajectory(rng, 120);
  TrocarTracker tracker(target, ceiling.camera);
  std::vector<double> rot_deg;
  int valid = 0;
  for (int f = 0; f < static_cast<int>(path.size()); ++f) {
    TrocarFrame frame = ceiling.renderer->Render(StandardFrameSpec(path[static_cast<std::size_t>(f)], rng));
    // Two whole crosses drawn at random, as `eval trocar` does.
    std::vector<const CrossTruth*> whole;
    for (const auto& c : frame.crosses)
      if (c.visible_points == kCrossFeatureCount) whole.push_back(&c);
    REQUIRE(whole.size() >= 2);
    std::shuffle(whole.begin(), whole.end(), rng);
    std::vector<std::vector<cv::Point>> keep(2);
    for (int k = 0; k < 2; ++k)
      for (const auto& p : whole[static_cast<std::size_t>(k)]->points_px) keep[static_cast<std::size_t>(k)].emplace_back(static_cast<int>(p.x()), static_cast<int>(p.y()));
    ObstructAllBut(frame.image, keep, rng);
    const TrackedFrame tracked = tracker.Track(frame.image, static_cast<std::int64_t>(f * 1e6 / 30));
    if (!tracked.pose.settled()) continue;
    ++valid;
    rot_deg.push_back(RotationErrorRad(tracked.pose.room_from_camera, frame.room_from_camera) * 180 / M_PI);
  }
  INFO("valid " << valid << "/" << path.size() << ", rotation median " << Median(rot_deg) << " deg p95 " << Percentile(rot_deg, 95));
  CHECK(valid >= 0.95 * static_cast<double>(path.size()));
  CHECK(Median(rot_deg) <= 0.1);
}

TEST_CASE("after a long frame gap tracking mode gives way to a full detection", "[vision][cross]") {
  // The prediction's uncertainty grows with the interval; once it no longer fits the edge search window
  // the tracker searches the whole image instead of refining crosses where they no longer are.
  const auto& ceiling = st::testing::Ceiling();
  const CrossTarget target(ceiling.map);
  std::mt19937 rng(9);
  const auto path = StandardTrajectory(rng, 300);
  TrocarTracker tracker(target, ceiling.camera);
  std::vector<double> pos_mm;
  int gaps_with_full_detection = 0, gaps = 0;
  std::int64_t last_f = -1;
  for (int f = 0; f < 300; f += (f % 40 < 4 ? 1 : 18)) {  // bursts of 30 Hz frames, then 0.6 s gaps
    const TrocarFrame frame = ceiling.renderer->Render(StandardFrameSpec(path[static_cast<std::size_t>(f)], rng));
    const TrackedFrame tracked = tracker.Track(frame.image, static_cast<std::int64_t>(f * 1e6 / 30));
    if (last_f >= 0 && f - last_f > 6) {
      ++gaps;
      gaps_with_full_detection += tracked.full_detection;
    }
    last_f = f;
    if (tracked.pose.settled()) pos_mm.push_back(TranslationErrorMm(tracked.pose.room_from_camera, frame.room_from_camera));
  }
  INFO(gaps_with_full_detection << "/" << gaps << " gaps searched the whole image; position max " << Percentile(pos_mm, 100) << " mm");
  CHECK(gaps > 3);
  CHECK(gaps_with_full_detection == gaps);
  CHECK(Percentile(pos_mm, 100) <= 2.0);
}
