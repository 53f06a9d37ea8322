// Both endoscope trackers on scenes of the laparoscope renderer (vision/render/laparoscope_renderer.h):
// tissue with vessels, fat, blood and wet highlights, one grasper (black shaft, steel jaws) at 50-150 mm.
// The tolerances: 2D tip median <= 3 px, axis angle <= 0.5 degrees, monocular 3D tip median <= 3 mm,
// stereo (5 mm baseline) 3D tip median <= 1.5 mm. The figures are printed with WARN for the report; the
// tests this build does not pass are hidden ([rendered-targets]) and named in the report.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "vision/endoscope/frangi_tracker.h"
#include "vision/endoscope/stereo_tip_tracker.h"
#include "vision/render/laparoscope_renderer.h"
#include "tests/vision/endoscope_sweep.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;

using st::testing::Median;

struct Errors {
  std::vector<double> tip_px, angle_deg, tip_mm, row_diff_px, disparity_px;
  int found = 0;
};

constexpr int kFrames = 16;

Errors MonocularErrors() {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(720, 576, 70.0 * kPi / 180.0);
  LaparoscopeSceneOptions scene;
  scene.tissue_point = Eigen::Vector3d(0, 0, 170);
  const LaparoscopeRenderer renderer(camera, scene);
  FrangiTrackerOptions options;
  options.camera = camera;
  FrangiTracker tracker(options);
  Errors e;
  for (int i = 0; i < kFrames; ++i) {
    const LaparoscopeFrame frame = renderer.Render(st::testing::SweepFrame(i, kFrames, 0.25));
    const auto& truth = frame.instruments.front();
    const TrackedFrame result = tracker.track(frame.image);
    if (result.instruments.empty()) continue;
    ++e.found;
    const InstrumentTrack& t = result.instruments.front();
    const Eigen::Vector2d truth_dir = (truth.axis_px1 - truth.axis_px0).normalized();
    e.tip_px.push_back((t.tip_px - truth.tip_px).norm());
    e.angle_deg.push_back(std::acos(std::clamp(std::abs(t.axis.dir.dot(truth_dir)), 0.0, 1.0)) * 180.0 / kPi);
    if (t.tip_in_camera_mm) e.tip_mm.push_back((*t.tip_in_camera_mm - truth.tip_in_camera).norm());
  }
  WARN("rendered monocular: found " << e.found << "/" << kFrames << ", 2D tip median " << Median(e.tip_px)
                                    << " px, axis angle median " << Median(e.angle_deg) << " deg, 3D tip median "
                                    << Median(e.tip_mm) << " mm");
  return e;
}

Errors StereoErrors() {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  LaparoscopeSceneOptions scene;
  scene.tissue_point = Eigen::Vector3d(0, 0, 170);
  const LaparoscopeRenderer renderer(camera, scene);
  StereoCamera stereo;
  stereo.left = camera;
  stereo.right = camera;
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0, 0);  // right camera at +5 mm along x
  StereoTipTracker tracker(stereo, StereoTipTrackerOptions{});
  Errors e;
  for (int i = 0; i < kFrames; ++i) {
    const StereoFrame frame = renderer.RenderStereo(st::testing::SweepFrame(i, kFrames, 0.25), 5.0);
    const auto& truth = frame.left.instruments.front();
    const TrackedFrame result = tracker.track(frame.left.image, frame.right.image);
    if (result.instruments.empty() || !result.instruments.front().tip_in_camera_mm) continue;
    ++e.found;
    const InstrumentTrack& t = result.instruments.front();
    e.tip_px.push_back((t.tip_px - truth.tip_px).norm());
    e.tip_mm.push_back((*t.tip_in_camera_mm - truth.tip_in_camera).norm());
    // A rectified rig: the two tips of one physical point share their row.
    if (!t.right_tip_px) continue;
    e.row_diff_px.push_back(std::abs(t.tip_px.y() - t.right_tip_px->y()));
    const double truth_disparity = truth.tip_px.x() - frame.right.instruments.front().tip_px.x();
    e.disparity_px.push_back(std::abs(t.tip_px.x() - t.right_tip_px->x() - truth_disparity));
  }
  WARN("rendered stereo: found " << e.found << "/" << kFrames << ", 2D tip median " << Median(e.tip_px)
                                 << " px, 3D tip median " << Median(e.tip_mm) << " mm, disparity error median "
                                 << Median(e.disparity_px) << " px");
  return e;
}

}  // namespace

// All the monocular tolerances on rendered scenes; the tip ones met since the head search
// (head_search.h) follows the steel jaws at full resolution and keeps the tissue's highlights apart.
TEST_CASE("the Frangi tracker finds the axis and the 2D and 3D tip of a rendered grasper", "[vision][endoscope][rendered]") {
  const Errors e = MonocularErrors();
  CHECK(e.found >= kFrames - 1);
  CHECK(Median(e.angle_deg) <= 0.5);
  CHECK(Median(e.tip_px) <= 3.0);
  CHECK(Median(e.tip_mm) <= 3.0);
}

// Each channel finds its own tip, and they may sit at different places along the shaft; triangulating
// those is centimetres off in depth at a 5 mm baseline. The tracker reports the one 3D point on the axis,
// so both tips are on one epipolar line (one row here). Frames with the shaft along the rows are exempt
// (the tracker then triangulates the tips as found); this sweep has none.
TEST_CASE("the stereo tip tracker reports both tips of one physical point", "[vision][endoscope][rendered]") {
  const Errors e = StereoErrors();
  CHECK(e.found >= kFrames - 2);
  REQUIRE(!e.row_diff_px.empty());
  CHECK(*std::max_element(e.row_diff_px.begin(), e.row_diff_px.end()) <= 0.5);
}

// The tip at the end of the jaws (stereo_head_end.h) and its depth by matching the head along the
// epipolar line (stereo_tip_disparity.h): at 100 mm one pixel of disparity is ~4 mm of depth, so 1.5 mm
// needs the disparity to a few tenths of a pixel.
TEST_CASE("the stereo tip tracker triangulates a rendered grasper with a 5 mm baseline", "[vision][endoscope][rendered]") {
  const Errors e = StereoErrors();
  CHECK(e.found >= kFrames - 2);
  CHECK(Median(e.tip_px) <= 3.0);
  CHECK(Median(e.tip_mm) <= 1.5);
  CHECK(Median(e.disparity_px) <= 0.3);
}
