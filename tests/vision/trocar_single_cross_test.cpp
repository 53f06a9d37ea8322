// One small cross alone, with no motion to go on, is the flat-target ambiguity at its worst: two poses tens
// of degrees apart fit it nearly as well. The tracker may report the pose, but only a settled one may be
// used, and a settled pose must be as good as its covariance says; the tip in the room and the safety
// rules downstream take settled poses as measurements.
#include <catch2/catch.hpp>

#include <random>

#include "vision/geometry/ceiling_pose.h"
#include "vision/standard_ceiling.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

using namespace st::vision;

TEST_CASE("a pose from one cross without a prior is settled only when its covariance covers its error", "[vision][trocar]") {
  const auto& ceiling = st::testing::Ceiling();
  const CrossTarget target(ceiling.map);
  std::mt19937 rng(5);
  int settled = 0, unsettled = 0;
  double worst_mahalanobis = 0;
  for (int i = 0; i < 40; ++i) {
    TrocarFrame frame = ceiling.renderer->Render(StandardFrameSpec(RandomStandardPose(rng), rng));
    std::vector<std::vector<cv::Point>> keep;
    for (const auto& cross : frame.crosses) {
      if (cross.visible_points != kCrossFeatureCount) continue;
      std::vector<cv::Point> outline;
      for (const auto& p : cross.points_px) outline.emplace_back(static_cast<int>(p.x()), static_cast<int>(p.y()));
      keep.push_back(outline);
      break;
    }
    if (keep.empty()) continue;
    ObstructAllBut(frame.image, keep, rng);
    TrocarTracker tracker(target, ceiling.camera);  // fresh: no prior
    const TrackedFrame tracked = tracker.Track(frame.image, 0);
    if (!tracked.pose.valid()) continue;
    if (!tracked.pose.settled()) {
      ++unsettled;
      CHECK(tracked.pose.alternative.has_value());
      continue;
    }
    ++settled;
    const Eigen::Isometry3d& estimate = tracked.pose.room_from_camera;
    Eigen::Matrix<double, 6, 1> error;
    const Eigen::AngleAxisd rotation(estimate.linear() * frame.room_from_camera.linear().transpose());
    error << rotation.angle() * rotation.axis(), estimate.translation() - frame.room_from_camera.translation();
    const double d2 = error.dot(tracked.pose.covariance.ldlt().solve(error));
    worst_mahalanobis = std::max(worst_mahalanobis, d2);
    INFO("frame " << i << ": rotation error " << RotationErrorRad(estimate, frame.room_from_camera) * 180 / M_PI << " deg, position "
                  << TranslationErrorMm(estimate, frame.room_from_camera) << " mm, squared Mahalanobis " << d2);
    // 6 degrees of freedom: chi-square 99.99 % is 27.9; four times that still catches a wrong solution,
    // which is thousands of sigmas away, while allowing for the covariance being a linearisation.
    CHECK(d2 <= 4 * 27.9);
  }
  WARN("one cross, no prior: " << settled << " settled, " << unsettled << " left ambiguous; worst squared Mahalanobis " << worst_mahalanobis);
  CHECK(settled + unsettled >= 30);
}
