// Both endoscope trackers on drawn scenes of known geometry (vision/endoscope/shaft_drawing.h): a grey
// 5 mm shaft over tissue, entering from the image border, moving smoothly at 50-150 mm. Tolerances are
// the issue's: 2D tip median <= 3 px, axis angle <= 0.5 degrees, monocular 3D tip median <= 3 mm; stereo
// with a 5 mm baseline 3D tip median <= 1.5 mm.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analytics/stats/summary.h"
#include "vision/endoscope/frangi_tracker.h"
#include "vision/endoscope/shaft_drawing.h"
#include "vision/endoscope/stereo_tip_tracker.h"
#include "tests/vision/endoscope_sweep.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;

DrawnShaft SweepShaft(int i, int n) {
  const auto pose = st::testing::Sweep(i, n);
  DrawnShaft shaft;
  shaft.tip_in_camera_mm = pose.tip_in_camera_mm;
  shaft.dir_to_handle = pose.dir_to_handle;
  return shaft;
}

using st::testing::Median;

}  // namespace

TEST_CASE("the Frangi tracker finds a drawn shaft's tip, axis and 3D tip", "[vision][endoscope][frangi]") {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(720, 576, 70.0 * kPi / 180.0);
  FrangiTrackerOptions options;
  options.camera = camera;
  options.shaft_radius_mm = 2.5;
  FrangiTracker tracker(options);
  std::vector<double> tip_px, angle_deg, tip_mm;
  const int n = 24;
  int found = 0;
  for (int i = 0; i < n; ++i) {
    cv::Mat image = DrawTissueBackground(cv::Size(camera.width, camera.height), 100 + i);
    const DrawnShaft shaft = SweepShaft(i, n);
    const Eigen::Vector2d tip = DrawShaft(image, camera, shaft);
    std::array<ImageLine, 2> truth;
    REQUIRE(ShaftSilhouette(camera, shaft, truth));
    const Eigen::Vector2d truth_dir = (truth[0].dir + truth[1].dir).normalized();
    const TrackedFrame frame = tracker.track(image);
    if (frame.instruments.empty()) continue;
    ++found;
    const InstrumentTrack& t = frame.instruments.front();
    tip_px.push_back((t.tip_px - tip).norm());
    angle_deg.push_back(std::acos(std::clamp(std::abs(t.axis.dir.dot(truth_dir)), 0.0, 1.0)) * 180.0 / kPi);
    if (t.tip_in_camera_mm) tip_mm.push_back((*t.tip_in_camera_mm - shaft.tip_in_camera_mm).norm());
  }
  WARN("found " << found << "/" << n << ", 2D tip median " << Median(tip_px) << " px, angle median " << Median(angle_deg)
                << " deg, 3D tip median " << Median(tip_mm) << " mm");
  CHECK(found >= n - 1);
  CHECK(Median(tip_px) <= 3.0);
  CHECK(Median(angle_deg) <= 0.5);
  CHECK(Median(tip_mm) <= 3.0);
}

TEST_CASE("the stereo tip tracker triangulates a drawn shaft's tip with a 5 mm baseline", "[vision][endoscope][stereo_tracker]") {
  StereoCamera stereo;
  stereo.left = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  stereo.right = stereo.left;
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0.0, 0.0);
  StereoTipTracker tracker(stereo, StereoTipTrackerOptions{});
  std::vector<double> tip_px, tip_mm;
  const int n = 24;
  int found = 0;
  for (int i = 0; i < n; ++i) {
    const DrawnShaft shaft = SweepShaft(i, n);
    DrawnShaft right_shaft = shaft;
    right_shaft.tip_in_camera_mm = stereo.right_from_left * shaft.tip_in_camera_mm;
    right_shaft.dir_to_handle = stereo.right_from_left.linear() * shaft.dir_to_handle;
    cv::Mat left = DrawTissueBackground(cv::Size(640, 480), 300 + i);
    cv::Mat right = left.clone();  // the same tissue: the trackers use the shaft only
    const Eigen::Vector2d tip = DrawShaft(left, stereo.left, shaft);
    DrawShaft(right, stereo.right, right_shaft);
    const TrackedFrame frame = tracker.track(left, right);
    if (frame.instruments.empty() || !frame.instruments.front().tip_in_camera_mm) continue;
    ++found;
    const InstrumentTrack& t = frame.instruments.front();
    tip_px.push_back((t.tip_px - tip).norm());
    tip_mm.push_back((*t.tip_in_camera_mm - shaft.tip_in_camera_mm).norm());
  }
  WARN("found " << found << "/" << n << ", 2D tip median " << Median(tip_px) << " px, 3D tip median " << Median(tip_mm) << " mm");
  CHECK(found >= n - 2);
  CHECK(Median(tip_px) <= 3.0);
  CHECK(Median(tip_mm) <= 1.5);
}
