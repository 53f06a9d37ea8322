// Instrument segmentation with a kinematic prior (issue 13, part 2). The must-show on rendered
// laparoscope scenes: Dice median at least 0.90 with the prior displaced by up to 20 px and 10 degrees,
// the alignment recovering the displacement to within 2 px. Fixed seeds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vision/segmentation/prior_segmenter.h"
#include "vision/segmentation/segmentation_scenes.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST_CASE("the shape prior's width follows P = F W / D", "[vision][prior_seg]") {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  for (double z : {60.0, 100.0, 150.0}) {
    InstrumentPrior prior;
    prior.tip_in_camera = Eigen::Vector3d(-40, 0, z);
    prior.axis_in_camera = Eigen::Vector3d(1, 0, 0);  // the shaft across the view, parallel to the image
    prior.jaw_length_mm = 0;
    const cv::Mat mask = ProjectShapePrior(camera, prior, ShapePriorOptions{});
    const int column = static_cast<int>(camera.cx + 10);
    const int width = cv::countNonZero(mask.col(column));
    CHECK(std::abs(width - camera.fx * prior.shaft_diameter_mm / z) <= 1.0);
  }
  InstrumentPrior behind;
  behind.tip_in_camera = Eigen::Vector3d(0, 0, -50);
  behind.axis_in_camera = Eigen::Vector3d(0, 0, -1);
  CHECK(cv::countNonZero(ProjectShapePrior(camera, behind, ShapePriorOptions{})) == 0);
}

TEST_CASE("phase correlation recovers a known rotation and shift of a drawn shape", "[vision][prior_seg]") {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  InstrumentPrior prior;
  prior.tip_in_camera = Eigen::Vector3d(-5, 8, 80);
  prior.axis_in_camera = Eigen::Vector3d(0.8, -0.5, -0.4);
  const cv::Mat u = ProjectShapePrior(camera, prior, ShapePriorOptions{});
  const Eigen::Vector2d tip = camera.project(prior.tip_in_camera);
  PriorAlignment truth;
  truth.centre_px = tip;
  truth.rotation_rad = 7.0 * kPi / 180.0;
  truth.shift_px = Eigen::Vector2d(12.0, -9.0);
  cv::Mat q;
  cv::warpAffine(u, q, cv::Mat(truth.image_from_prior()), u.size(), cv::INTER_LINEAR);
  q.convertTo(q, CV_32F, 1.0 / 255.0);
  cv::Mat noise(q.size(), CV_32F);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.15);
  q += noise;
  const PriorAlignment found = AlignPrior(u, q, PriorAlignmentOptions{}, tip);
  CHECK(found.rotation_used);
  CHECK(std::abs(found.rotation_rad - truth.rotation_rad) < 0.5 * kPi / 180.0);
  CHECK((found.Apply(tip) - truth.Apply(tip)).norm() < 1.0);
  const Eigen::Vector2d far = tip + 120.0 * Eigen::Vector2d(0.8, -0.5).normalized();
  CHECK((found.Apply(far) - truth.Apply(far)).norm() < 2.0);
}

TEST_CASE("kinematic-prior segmentation of rendered scenes: Dice median >= 0.90, prior recovered within 2 px", "[vision][prior_seg]") {
  SegmentationSceneOptions scene_options;
  scene_options.seed = 11;
  const SegmentationScenes scenes(scene_options);
  const PriorSegmenter segmenter(scenes.camera(), PriorSegmenterOptions{});
  std::vector<double> dice, dice_unaligned, tip_error_px;
  constexpr int kFrames = 12;
  for (int i = 0; i < kFrames; ++i) {
    const SegmentationScene s = scenes.Make(i);
    const PriorSegmentation r = segmenter.Segment(s.frame.image, s.displaced);
    const cv::Mat truth = s.frame.mask > 0;
    dice.push_back(Dice(r.mask, truth));
    dice_unaligned.push_back(Dice(r.prior, truth));
    const Eigen::Vector2d displaced_tip = scenes.camera().project(s.displaced.tip_in_camera);
    tip_error_px.push_back((r.alignment.Apply(displaced_tip) - scenes.camera().project(s.truth.tip_in_camera)).norm());
  }
  WARN("prior segmentation: Dice median " << Median(dice) << " (prior as displaced " << Median(dice_unaligned)
                                          << "), tip after alignment median " << Median(tip_error_px) << " px, max "
                                          << *std::max_element(tip_error_px.begin(), tip_error_px.end()) << " px");
  CHECK(Median(dice) >= 0.90);
  CHECK(Median(dice_unaligned) < 0.8);  // the displacement matters: without the alignment the must-show fails
  CHECK(Median(tip_error_px) <= 2.0);
  CHECK(std::count_if(tip_error_px.begin(), tip_error_px.end(), [](double e) { return e <= 2.0; }) >= kFrames * 9 / 10);
}

TEST_CASE("prior segmentation refuses bad options and frames with a clear message", "[vision][prior_seg]") {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(320, 240, 70.0 * kPi / 180.0);
  PriorSegmenterOptions bad;
  bad.mask.threshold = 1.5;
  CHECK_THROWS_WITH(PriorSegmenter(camera, bad), Catch::Contains("threshold"));
  bad = PriorSegmenterOptions{};
  bad.alignment.whitening = -1;
  CHECK_THROWS_WITH(PriorSegmenter(camera, bad), Catch::Contains("whitening"));
  const PriorSegmenter segmenter(camera, PriorSegmenterOptions{});
  CHECK_THROWS_WITH(segmenter.Segment(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0)), InstrumentPrior{}), Catch::Contains("camera's size"));
  InstrumentPrior nan_prior;
  nan_prior.tip_in_camera.x() = std::nan("");
  CHECK_THROWS_WITH(segmenter.Segment(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0)), nan_prior), Catch::Contains("finite"));
  const cv::Mat a = cv::Mat::zeros(10, 10, CV_8U), b = cv::Mat::zeros(10, 10, CV_8U);
  CHECK(Dice(a, b) == 1.0);
  cv::Mat c = a.clone();
  c(cv::Rect(0, 0, 5, 10)).setTo(255);
  CHECK(Dice(c, c) == 1.0);
  CHECK(Dice(c, 255 - c) == 0.0);
  CHECK_THROWS(Dice(a, cv::Mat::zeros(5, 5, CV_8U)));
}
