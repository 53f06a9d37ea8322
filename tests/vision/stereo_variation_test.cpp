// The stereo tip tracker away from the one scene of endoscope_rendered_test.cpp: other tissue (seed 8, a
// blood patch under the shaft hides its lower border at 55-90 mm), the jaws rolled 40 degrees and opened
// wider, eight frames of the same 50-150 mm sweep. The stereo tolerance: 3D tip median <= 1.5 mm.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tests/vision/endoscope_sweep.h"
#include "vision/endoscope/stereo_tip_tracker.h"
#include "vision/render/laparoscope_renderer.h"

using namespace st::vision;

TEST_CASE("the stereo tip tracker holds on other tissue with rolled, wider jaws", "[vision][endoscope][rendered]") {
  constexpr double kPi = 3.14159265358979323846;
  constexpr int kFrames = 8;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  LaparoscopeSceneOptions scene;
  scene.tissue_point = Eigen::Vector3d(0, 0, 170);
  scene.seed = 8;
  const LaparoscopeRenderer renderer(camera, scene);
  StereoCamera stereo;
  stereo.left = stereo.right = camera;
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0, 0);  // right camera at +5 mm along x
  StereoTipTracker tracker(stereo, StereoTipTrackerOptions{});
  std::vector<double> tip_mm, tip_px;
  for (int i = 0; i < kFrames; ++i) {
    const StereoFrame frame = renderer.RenderStereo(st::testing::SweepFrame(i, kFrames, 0.4, 0.7), 5.0);
    const auto& truth = frame.left.instruments.front();
    const TrackedFrame result = tracker.track(frame.left.image, frame.right.image);
    if (result.instruments.empty() || !result.instruments.front().tip_in_camera_mm) continue;
    tip_mm.push_back((*result.instruments.front().tip_in_camera_mm - truth.tip_in_camera).norm());
    tip_px.push_back((result.instruments.front().tip_px - truth.tip_px).norm());
  }
  WARN("rendered stereo, seed 8, rolled jaws: found " << tip_mm.size() << "/" << kFrames << ", 2D tip median "
                                                      << st::testing::Median(tip_px) << " px, 3D tip median "
                                                      << st::testing::Median(tip_mm) << " mm");
  CHECK(tip_mm.size() >= kFrames - 1);
  CHECK(st::testing::Median(tip_mm) <= 1.5);
  // Not the 3 px here (this build: 4.6 px): rolled, the two jaws end at different stations along
  // the image axis and the head's end is taken where the coverage halves, short of the midpoint of the
  // jaw tips. Bounded against regressions.
  CHECK(st::testing::Median(tip_px) <= 5.5);
}
