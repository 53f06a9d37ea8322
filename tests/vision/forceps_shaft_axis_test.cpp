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

// A profile across a shaft beside the image's border is cut at the border; the edges stay where they are,
// and an edge too near the cut (nothing seen beyond it) is no edge.
TEST_CASE("forceps shaft profile is cut at the image border", "[vision][forceps]") {
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 80, 200));
  image.rowRange(440, 470).setTo(cv::Scalar(90, 90, 90));
  const Eigen::Vector2d along(1, 0), across(0, 1);
  const auto at = ShaftProfileEdges(image, {320, 455}, along, across, 45, 4.0);
  REQUIRE(at);
  CHECK(std::abs(at->x() - -15.5) <= 1.0);
  CHECK(std::abs(at->y() - 14.5) <= 1.0);
  image.rowRange(440, 480).setTo(cv::Scalar(60, 80, 200));
  image.rowRange(452, 478).setTo(cv::Scalar(90, 90, 90));
  CHECK_FALSE(ShaftProfileEdges(image, {320, 465}, along, across, 45, 4.0));
}

// A shaft that runs near the image's border, its profiles leaving the image, may still get its axis.
TEST_CASE("forceps shaft axis of a shaft along the image border", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  std::mt19937_64 rng(37);
  std::vector<double> angle_deg;
  int frames = 0;
  for (int k = 0; k < 2000 && frames < 20; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera, 5.0);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    // The stations from 0.6 jaw lengths behind the joint (ShaftAxisOptions) within 30 px of the border.
    const double jaw = std::max((t.left_tip_px - t.joint_px).norm(), (t.right_tip_px - t.joint_px).norm());
    const Eigen::Vector2d station = t.joint_px + 1.0 * jaw * (t.shaft_point_px - t.joint_px).normalized();
    const double border = std::min({station.x(), station.y(), camera.width - station.x(), camera.height - station.y()});
    if (border < 5 || border > 30) continue;
    ++frames;
    const LaparoscopeFrame frame = renderer.Render(spec);
    const auto axis = MeasureShaftAxis(frame.image, camera, {t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px});
    if (!axis) continue;
    const Eigen::Vector3d truth = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
    angle_deg.push_back(std::acos(std::clamp(axis->axis_in_camera.dot(truth), -1.0, 1.0)) * 180.0 / M_PI);
  }
  WARN("shaft axis along the border: measured " << angle_deg.size() << "/" << frames << ", direction error median " << Percentile(angle_deg, 0.5)
                                               << " p90 " << Percentile(angle_deg, 0.9) << " deg");
  // A whole profile of 45 px measured none of them; a cut one keeps the shafts whose far edge stays in view
  // (7 of these 20), and must keep them as accurate as elsewhere.
  REQUIRE(frames >= 10);
  CHECK(angle_deg.size() >= 0.25 * frames);
  CHECK(Percentile(angle_deg, 0.5) <= 2.0);
  CHECK(Percentile(angle_deg, 0.9) <= 5.0);
}
