// The shaft's silhouette end (vision/forceps/shaft_end.h) on rendered Maryland dissector frames: found where
// the shaft meets its clevis, a clevis length behind the jaws' pivot, from the axis measured on the true
// parts; and not found on a profile that never matches the edges.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "tests/vision/forceps_test_scenes.h"
#include "vision/forceps/shaft_end.h"

using namespace st::vision;

TEST_CASE("forceps shaft end lies a clevis length behind the pivot on rendered dissector frames", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const InstrumentAppearance look = MarylandDissectorAppearance();
  const auto frames = st::vision::testing::RandomForcepsFrames(23, 41, 40, look);
  std::vector<double> errors_px;
  int measured = 0;
  for (const auto& f : frames) {
    const ForcepsTruth& t = f.truth;
    const PartPoints parts{t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px};
    ShaftAxisOptions shaft;
    shaft.clevis_jaws = look.clevis_length_mm / t.jaw_length_mm;
    const auto axis = MeasureShaftAxis(f.frame.image, camera, parts, shaft);
    if (!axis) continue;
    ++measured;
    const auto end = FindShaftEndPx(f.frame.image, axis->edges, parts, static_cast<int>(shaft.max_half_width_px), shaft.min_step);
    const Eigen::Vector3d towards_shaft = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
    const Eigen::Vector2d true_end = camera.project(t.joint_in_camera + look.clevis_length_mm * towards_shaft);
    errors_px.push_back(end ? (*end - true_end).norm() : 1e9);
  }
  REQUIRE(measured >= 20);
  std::sort(errors_px.begin(), errors_px.end());
  const double median = errors_px[errors_px.size() / 2];
  const auto within = std::count_if(errors_px.begin(), errors_px.end(), [](double e) { return e <= 4.0; });
  WARN("shaft end: median error " << median << " px, within 4 px in " << within << "/" << errors_px.size() << " frames with an axis");
  // The tracker weighs the pivot with sigma 1.5 mm along the axis, ~10 px at the renders' 50-80 mm: an end
  // found to a few px keeps it well inside.
  CHECK(median <= 2.5);
  CHECK(within >= 0.8 * static_cast<double>(errors_px.size()));
}

TEST_CASE("forceps shaft end needs two edge points a side", "[vision][forceps]") {
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar(60, 70, 160));
  ShaftEdges edges;
  edges.side_px[0] = {Eigen::Vector2d(40, 50)};
  edges.side_px[1] = {Eigen::Vector2d(40, 70), Eigen::Vector2d(80, 70)};
  const PartPoints parts{Eigen::Vector2d(10, 60), Eigen::Vector2d(10, 60), Eigen::Vector2d(20, 60), Eigen::Vector2d(100, 60)};
  CHECK_FALSE(FindShaftEndPx(image, edges, parts, 45, 4.0).has_value());
  edges.side_px[0].push_back(Eigen::Vector2d(80, 50));
  CHECK_FALSE(FindShaftEndPx(image, edges, parts, 45, 4.0).has_value());  // no shaft in the image at all
}
