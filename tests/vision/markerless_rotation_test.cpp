// Markerless mode (issue 4): rotation relative to the first frame from natural ceiling features, over 60 s
// of rendered pivoting under the standard noise; the drift must stay below 0.5 degrees.
#include <catch2/catch.hpp>

#include <cstdio>

#include "vision/rig/rig.h"
#include "vision/render/standard_conditions.h"
#include "vision/render/trocar_motion.h"
#include "vision/standard_ceiling.h"
#include "vision/trocar/markerless_rotation.h"

using namespace st;

namespace {

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("markerless rotation drifts less than 0.5 degrees over 60 s of pivoting", "[markerless]") {
  const auto& ceiling = testing::Ceiling();
  vision::MarkerlessOptions options;
  options.roi = cv::Rect(80, 60, 480, 360);  // the user's region: the middle of the view
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  vision::MarkerlessRotationTracker tracker(ceiling.camera, trocar_from_camera.inverse().translation(), options);
  vision::TrocarMotionOptions motion;
  motion.fps = 10;  // 60 s in 600 frames keeps the test short; 30 Hz only makes each step smaller
  motion.seed = 5;
  const auto samples = vision::GenerateTrocarMotion(motion, 600);
  std::mt19937 rng(41);
  // One exposure for the sequence (a camera's gain and white balance drift slowly); noise, blur, JPEG
  // and occluders per frame as in the standard conditions.
  const vision::ImagingOptions imaging = vision::StandardImaging(rng);
  Eigen::Matrix3d room_from_reference = Eigen::Matrix3d::Identity();
  double max_err = 0, final_err = 0, max_motion = 0;
  int ok = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    vision::TrocarFrameSpec spec = vision::StandardFrameSpec(samples[i].room_from_trocar * trocar_from_camera, rng);
    spec.imaging.gain = imaging.gain;
    spec.imaging.colour_temperature_k = imaging.colour_temperature_k;
    const vision::TrocarFrame frame = ceiling.renderer->Render(spec);
    const vision::MarkerlessFrame result = tracker.Track(frame.image);
    const Eigen::Matrix3d room_from_camera = frame.room_from_camera.linear();
    if (i == 0) room_from_reference = room_from_camera;
    const Eigen::Matrix3d truth = room_from_reference.transpose() * room_from_camera;
    max_motion = std::max(max_motion, AngleDeg(Eigen::Matrix3d::Identity(), truth));
    if (!result.ok) continue;
    ++ok;
    final_err = AngleDeg(result.reference_from_camera, truth);
    max_err = std::max(max_err, final_err);
  }
  std::printf("markerless: %d/%zu frames ok over %.0f s, rotation up to %.1f deg from the reference; drift max %.3f deg, final %.3f deg\n",
              ok, samples.size(), samples.back().t_s, max_motion, max_err, final_err);
  CHECK(ok >= 0.95 * static_cast<double>(samples.size()));
  CHECK(max_motion > 10.0);  // the sequence really pivots
  CHECK(max_err < 0.5);
}

TEST_CASE("markerless tracker refuses bad options and frames", "[markerless]") {
  const auto& ceiling = testing::Ceiling();
  const Eigen::Vector3d pivot(40, 0, -80);
  vision::MarkerlessOptions outside;
  outside.roi = cv::Rect(600, 400, 100, 100);
  CHECK_THROWS_AS(vision::MarkerlessRotationTracker(ceiling.camera, pivot, outside), std::invalid_argument);
  vision::MarkerlessOptions bad;
  bad.window_px = 4;
  CHECK_THROWS_AS(vision::MarkerlessRotationTracker(ceiling.camera, pivot, bad), std::invalid_argument);
  vision::MarkerlessRotationTracker tracker(ceiling.camera, pivot);
  CHECK_THROWS_AS(tracker.Track(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0))), std::invalid_argument);
  // A blank ceiling has nothing to track: not ok, and no throw.
  CHECK_FALSE(tracker.Track(cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 200, 200))).ok);
}
