// Pivot calibration from 20 s of a trocar pivoting about its incision, with the poses tracked from rendered
// standard-condition frames: the incision in the room and in the camera frame (where the rig puts the pivot).
// The covariance-weighted fit (vision/geometry/pivot_fit.h) lands 0.22 mm from the incision on this
// recording (0.21, 0.21 and 0.06 mm with motion seeds 10-12). What limits it is bias, not noise: a trocar
// pose error that follows the tilt moves the fitted pivot by as much, so the check stays at the requirement.
#include <catch2/catch.hpp>

#include <cstdio>

#include "vision/geometry/pivot_fit.h"
#include "vision/rig/rig.h"
#include "vision/render/trocar_motion.h"
#include "vision/standard_ceiling.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

using namespace st;

TEST_CASE("pivot calibration from 20 s of tracked pivoting finds the incision within 1 mm", "[pivot_calibration]") {
  const auto& ceiling = testing::Ceiling();
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  const vision::CrossTarget target(ceiling.map);
  vision::TrocarTracker tracker(target, ceiling.camera);
  vision::TrocarMotionOptions motion;
  motion.fps = 30;  // 20 s at 30 Hz
  motion.seed = 9;
  const auto samples = vision::GenerateTrocarMotion(motion, 600);
  std::mt19937 rng(3);
  std::vector<Eigen::Isometry3d> room_from_camera;
  std::vector<Eigen::Matrix<double, 6, 6>> covariance;
  for (const auto& sample : samples) {
    const vision::TrocarFrameSpec spec = vision::StandardFrameSpec(sample.room_from_trocar * trocar_from_camera, rng);
    const vision::TrocarFrame frame = ceiling.renderer->Render(spec);
    const vision::TrackedFrame pose = tracker.Track(frame.image, static_cast<std::int64_t>(sample.t_s * 1e6));
    if (pose.pose.status != vision::PoseStatus::kOk) continue;
    room_from_camera.push_back(pose.pose.room_from_camera);
    covariance.push_back(pose.pose.covariance);
  }
  REQUIRE(room_from_camera.size() >= 450);
  const auto unweighted = vision::PivotCalibration(room_from_camera);
  REQUIRE(unweighted.has_value());
  std::printf("pivot calibration, unweighted: pivot in room error %.3f mm\n", (unweighted->pivot_in_world - motion.pivot_in_room).norm());
  const auto fit = vision::PivotCalibration(room_from_camera, covariance);
  REQUIRE(fit.has_value());
  const Eigen::Vector3d pivot_in_camera_truth = trocar_from_camera.inverse() * Eigen::Vector3d::Zero();
  const double room_err = (fit->pivot_in_world - motion.pivot_in_room).norm();
  const double camera_err = (fit->tip_in_tool - pivot_in_camera_truth).norm();
  std::printf("pivot calibration: %zu poses, pivot in room error %.3f mm, in camera %.3f mm, RMS %.3f mm\n",
              room_from_camera.size(), room_err, camera_err, fit->rms_residual);
  CHECK(room_err <= 1.0);
  CHECK(camera_err <= 1.0);
}
