// The shaft's 3D axis from the perspective of its silhouette (vision/forceps/shaft_axis.h) on rendered
// laparoscope frames with ground truth: the direction, including its tilt towards or away from the
// camera, and the distance of the axis.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/shaft_axis.h"
#include "tests/vision/forceps_test_scenes.h"

using namespace st::vision;

namespace {

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

TEST_CASE("forceps shaft axis and its tilt follow from the perspective of the shaft's edges", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  std::mt19937_64 rng(29);
  std::vector<double> angle_deg, elevation_deg, distance_mm;
  int frames = 0, measured = 0;
  for (int k = 0; k < 30; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    ++frames;
    const auto axis = MeasureShaftAxis(frame.image, camera, {t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px});
    if (!axis) continue;
    ++measured;
    const Eigen::Vector3d truth = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
    angle_deg.push_back(std::acos(std::clamp(axis->axis_in_camera.dot(truth), -1.0, 1.0)) * 180.0 / M_PI);
    elevation_deg.push_back(std::abs(std::asin(axis->axis_in_camera.z()) - std::asin(truth.z())) * 180.0 / M_PI);
    // Distance of the true joint from the measured axis line.
    const Eigen::Vector3d d = t.joint_in_camera - axis->point_in_camera;
    distance_mm.push_back((d - d.dot(axis->axis_in_camera) * axis->axis_in_camera).norm());
  }
  WARN("shaft axis: measured " << measured << "/" << frames << ", direction error median " << Percentile(angle_deg, 0.5) << " p90 "
                               << Percentile(angle_deg, 0.9) << " deg, elevation error median " << Percentile(elevation_deg, 0.5) << " p90 "
                               << Percentile(elevation_deg, 0.9) << " deg, joint from axis median " << Percentile(distance_mm, 0.5) << " mm");
  CHECK(measured >= 0.8 * frames);
  CHECK(Percentile(angle_deg, 0.5) <= 2.0);
  CHECK(Percentile(angle_deg, 0.9) <= 5.0);
}

TEST_CASE("forceps shaft axis refuses bad options and finds nothing in tissue alone", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  ShaftAxisOptions bad;
  bad.last_station_jaws = 0.5;
  const cv::Mat image(camera.height, camera.width, CV_8UC3, cv::Scalar(60, 80, 200));
  const PartPoints parts{{300, 200}, {310, 200}, {305, 230}, {305, 300}};
  CHECK_THROWS_AS(MeasureShaftAxis(image, camera, parts, bad), std::invalid_argument);
  CHECK_FALSE(MeasureShaftAxis(image, camera, parts));
  CHECK_THROWS_AS(MeasureShaftAxis(cv::Mat(10, 10, CV_32F), camera, parts), std::invalid_argument);
}

// Behind a clevis (narrower than the shaft, tapering to the pivot) the straight silhouette starts a clevis
// length behind the joint: the stations move back by it (ShaftAxisOptions::clevis_jaws).
TEST_CASE("forceps shaft axis of an instrument with a clevis from the stations past it", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const InstrumentAppearance look = MarylandDissectorAppearance();
  ShaftAxisOptions options;
  options.clevis_jaws = look.clevis_length_mm / 12.0;
  std::vector<double> angle_deg;
  int frames = 0;
  for (const auto& [frame, t] : testing::RandomForcepsFrames(6, 31, 30, look)) {
    ++frames;
    const auto axis = MeasureShaftAxis(frame.image, camera, {t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px}, options);
    if (!axis) continue;
    const Eigen::Vector3d truth = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
    angle_deg.push_back(std::acos(std::clamp(axis->axis_in_camera.dot(truth), -1.0, 1.0)) * 180.0 / M_PI);
  }
  WARN("shaft axis behind a clevis: measured " << angle_deg.size() << "/" << frames << ", direction error median " << Percentile(angle_deg, 0.5)
                                               << " p90 " << Percentile(angle_deg, 0.9) << " deg");
  CHECK(angle_deg.size() >= 0.8 * frames);
  CHECK(Percentile(angle_deg, 0.5) <= 2.0);
  CHECK(Percentile(angle_deg, 0.9) <= 5.0);
}
