// The forceps tracker's search hint (ForcepsSearchHint): a lost instrument is searched for around another
// source's head first, then on the whole frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

#include "forceps_test_model.h"
#include "vision/forceps/forceps_model.h"
#include "vision/forceps/forceps_tracker.h"
#include "vision/forceps/forceps_truth.h"

using namespace st::vision;

namespace {

using st::testing::ForcepsTestModel;

struct HintedFrame {
  cv::Mat image;
  ForcepsTruth truth;
  ForcepsSearchHint at_head;
};

std::vector<HintedFrame> Frames(int n) {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(41));
  std::mt19937_64 rng(43);
  std::vector<HintedFrame> out;
  for (int f = 0; f < n; ++f) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera, 60.0);
    HintedFrame h;
    h.image = renderer.Render(spec).image;
    h.truth = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    h.at_head.head_px = h.truth.joint_px;
    h.at_head.towards_handle = (h.truth.shaft_point_px - h.truth.joint_px).normalized();
    h.at_head.jaw_px = (h.truth.left_tip_px - h.truth.joint_px).norm();
    out.push_back(h);
  }
  return out;
}

}  // namespace

TEST_CASE("a search hint at the instrument's head finds it in the hint's region", "[vision][forceps]") {
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  ForcepsTracker tracker(ForcepsTestModel(), options);
  int in_region = 0, joint_near = 0;
  const auto frames = Frames(6);
  for (const HintedFrame& f : frames) {
    tracker.reset();  // each frame a re-acquisition
    const ForcepsPose pose = tracker.track(f.image, f.at_head);
    if (pose.status != ForcepsStatus::kOk) continue;
    if (!pose.full_frame && pose.roi.contains(cv::Point(static_cast<int>(f.truth.joint_px.x()), static_cast<int>(f.truth.joint_px.y()))))
      ++in_region;
    if ((pose.parts.joint - f.truth.joint_px).norm() <= 10.0) ++joint_near;
  }
  // Found without the whole-frame search in (nearly) every frame, the joint where the truth has it.
  CHECK(in_region >= 5);
  CHECK(joint_near >= 5);
}

TEST_CASE("a search hint far from the instrument still lets the whole frame find it", "[vision][forceps]") {
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  ForcepsTracker tracker(ForcepsTestModel(), options);
  int found = 0;
  const auto frames = Frames(6);
  for (const HintedFrame& f : frames) {
    tracker.reset();
    ForcepsSearchHint wrong = f.at_head;
    // The image's far corner from the joint: no part of the instrument within the region.
    wrong.head_px = Eigen::Vector2d(f.truth.joint_px.x() < 320 ? 600 : 40, f.truth.joint_px.y() < 240 ? 440 : 40);
    const ForcepsPose pose = tracker.track(f.image, wrong);
    if (pose.status == ForcepsStatus::kOk && (pose.parts.joint - f.truth.joint_px).norm() <= 10.0) ++found;
  }
  CHECK(found >= 5);
}

TEST_CASE("a search hint without a finite head or a unit direction is refused", "[vision][forceps]") {
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  ForcepsTrackerOptions bad = options;
  bad.hint_shaft_probability = 1.5;
  CHECK_FALSE(bad.Check().empty());
  ForcepsTrainingOptions small;
  small.frames = 12;
  small.forest.trees = 4;
  ForcepsTracker tracker(std::make_shared<const ForcepsModel>(TrainForcepsModel(small)), options);
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(90, 80, 200));
  ForcepsSearchHint hint;
  hint.head_px = Eigen::Vector2d(NAN, 10);
  CHECK_THROWS_AS(tracker.track(image, hint), std::invalid_argument);
  hint.head_px = Eigen::Vector2d(100, 100);
  hint.towards_handle = Eigen::Vector2d(2, 0);
  CHECK_THROWS_AS(tracker.track(image, hint), std::invalid_argument);
  hint.towards_handle = Eigen::Vector2d(0, 1);
  hint.jaw_px = -3;
  CHECK_THROWS_AS(tracker.track(image, hint), std::invalid_argument);
  hint.jaw_px = 40;
  CHECK_NOTHROW(tracker.track(image, hint));
}
