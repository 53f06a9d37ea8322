// The tip of a jaw ending over the other jaw, from the silhouette (vision/forceps/jaw_overlap.h): found on
// two grey capsules a few px apart on red, not on one capsule (closed jaws, or one jaw straight behind the
// other), and rarely on rendered closed jaws.
#include <catch2/catch.hpp>

#include <random>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/jaw_overlap.h"

using namespace st::vision;

namespace {

cv::Mat Jaws(const Eigen::Vector2d& joint, const Eigen::Vector2d& long_tip, const std::optional<Eigen::Vector2d>& short_tip) {
  cv::Mat image(300, 300, CV_8UC3, cv::Scalar(70, 90, 200));  // tissue: R - G = 110
  const auto P = [](const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x() * 16)), static_cast<int>(std::lround(p.y() * 16))); };
  // Capsules of radius 7 px: thick lines have round ends.
  cv::line(image, P(joint), P(long_tip), cv::Scalar(150, 150, 150), 14, cv::LINE_AA, 4);
  if (short_tip) cv::line(image, P(joint), P(*short_tip), cv::Scalar(170, 170, 170), 14, cv::LINE_AA, 4);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.7);
  return image;
}

}  // namespace

TEST_CASE("forceps jaw overlap: the end of a jaw over the other is found from the silhouette", "[vision][forceps]") {
  const Eigen::Vector2d joint(80, 150), long_tip(160, 150);
  for (double across : {-3.5, 2.5, 4.0}) {
    const Eigen::Vector2d short_tip(130, 150 + across);
    const auto found = FindTipOverJaw(Jaws(joint, long_tip, short_tip), joint, long_tip);
    REQUIRE(found);
    CHECK((*found - short_tip).norm() <= 3.0);
  }
  CHECK_FALSE(FindTipOverJaw(Jaws(joint, long_tip, std::nullopt), joint, long_tip));                        // closed
  CHECK_FALSE(FindTipOverJaw(Jaws(joint, long_tip, Eigen::Vector2d(130, 150)), joint, long_tip));           // straight behind
  JawOverlapOptions bad;
  bad.min_offset_px = 0;
  CHECK_THROWS_AS(FindTipOverJaw(Jaws(joint, long_tip, std::nullopt), joint, long_tip, bad), std::invalid_argument);
  CHECK_THROWS_AS(FindTipOverJaw(cv::Mat(10, 10, CV_8U), joint, long_tip), std::invalid_argument);
}

TEST_CASE("forceps jaw overlap finds no jaw end on rendered closed jaws", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(14));
  std::mt19937_64 rng(71);
  int closed = 0, false_ends = 0;
  for (int k = 0; k < 200 && closed < 20; ++k) {
    LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    spec.instruments.front().jaw_opening_rad = 0.0;
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    if (!t.all_in_image) continue;
    ++closed;
    false_ends += FindTipOverJaw(renderer.Render(spec).image, t.joint_px, t.left_tip_px) ? 1 : 0;
  }
  WARN("jaw overlap: a jaw end found on " << false_ends << " of " << closed << " rendered closed jaws");
  REQUIRE(closed >= 15);
  CHECK(false_ends <= 0.1 * closed);
}
