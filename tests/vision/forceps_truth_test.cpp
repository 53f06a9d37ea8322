// The forceps part truth reproduces the renderer's jaw geometry: every part lands on the instrument's
// pixels of the rendered mask, the jaws have the catalogue length, and the opening is the angle between them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_opening.h"
#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_truth.h"

using namespace st::vision;

namespace {

bool OnMask(const cv::Mat& mask, const Eigen::Vector2d& px) {
  const int x = static_cast<int>(std::lround(px.x())), y = static_cast<int>(std::lround(px.y()));
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uchar>(y, x) == 1;
}

}  // namespace

TEST_CASE("forceps truth lands on the rendered instrument and has the renderer's jaw geometry", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(3));
  std::mt19937_64 rng(11);
  for (int k = 0; k < 12; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const auto& ins = spec.instruments.front();
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, ins);
    REQUIRE(t.all_in_image);
    CHECK(OnMask(frame.mask, t.left_tip_px));
    CHECK(OnMask(frame.mask, t.right_tip_px));
    CHECK(OnMask(frame.mask, t.joint_px));
    CHECK(OnMask(frame.mask, t.shaft_point_px));
    CHECK((t.left_tip_in_camera - t.joint_in_camera).norm() == Approx(ins.jaw_length_mm).epsilon(1e-9));
    CHECK((t.right_tip_in_camera - t.joint_in_camera).norm() == Approx(ins.jaw_length_mm).epsilon(1e-9));
    const double angle = std::acos((t.left_tip_in_camera - t.joint_in_camera).normalized().dot((t.right_tip_in_camera - t.joint_in_camera).normalized()));
    CHECK(angle == Approx(ins.jaw_opening_rad).margin(1e-6));
    // The renderer's own tip truth is the midpoint of the jaw tips.
    CHECK((0.5 * (t.left_tip_in_camera + t.right_tip_in_camera) - frame.instruments.front().tip_in_camera).norm() < 1e-9);
    // Left is on the left looking from the shaft towards the joint (image y down).
    const Eigen::Vector2d d = t.joint_px - t.shaft_point_px, l = t.left_tip_px - t.joint_px, r = t.right_tip_px - t.joint_px;
    CHECK(d.x() * l.y() - d.y() * l.x() <= d.x() * r.y() - d.y() * r.x());
  }
}

TEST_CASE("forceps truth refuses a broken instrument and reports parts out of view", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  LaparoscopeInstrument ins;
  ins.jaw_length_mm = -1;
  CHECK_THROWS_AS(ComputeForcepsTruth(camera, Eigen::Isometry3d::Identity(), ins), std::invalid_argument);
  ins = LaparoscopeInstrument{};
  ins.tip_in_scene = Eigen::Vector3d(500, 0, 70);
  const ForcepsTruth t = ComputeForcepsTruth(camera, Eigen::Isometry3d::Identity(), ins);
  CHECK_FALSE(t.any_in_image);
}

TEST_CASE("the 3D jaw opening is recovered from exact parts and the rendered shaft width", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  std::mt19937_64 rng(17);
  std::vector<double> errors;
  for (int k = 0; k < 20; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    const auto fit = FitForcepsOpening(frame.image, camera, {t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px});
    REQUIRE(fit);
    errors.push_back(std::abs(fit->opening_rad - t.opening_rad) * 180.0 / M_PI);
  }
  std::sort(errors.begin(), errors.end());
  CHECK(errors[errors.size() / 2] <= 5.0);
}

TEST_CASE("the previous opening chooses between equally good 3D jaw fits, never a worse one", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(6));
  std::mt19937_64 rng(23);
  ForcepsOpeningOptions options;
  options.equal_fit_rms_px = 0.2;  // the choice by continuity, off by default (forceps_opening.h says why)
  std::vector<double> free_errors, continued_errors;
  for (int k = 0; k < 20; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    const LaparoscopeFrame frame = renderer.Render(spec);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    const PartPoints parts{t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px};
    const auto free = FitForcepsOpening(frame.image, camera, parts, options);
    // A previous frame 2 degrees away from the truth, as a jaw moves between frames.
    const auto continued = FitForcepsOpening(frame.image, camera, parts, options, t.opening_rad + 2.0 * M_PI / 180.0);
    REQUIRE(free);
    REQUIRE(continued);
    CHECK(continued->rms_px <= free->rms_px + options.equal_fit_rms_px + 1e-9);
    free_errors.push_back(std::abs(free->opening_rad - t.opening_rad) * 180.0 / M_PI);
    continued_errors.push_back(std::abs(continued->opening_rad - t.opening_rad) * 180.0 / M_PI);
  }
  std::sort(free_errors.begin(), free_errors.end());
  std::sort(continued_errors.begin(), continued_errors.end());
  CHECK(continued_errors[continued_errors.size() / 2] <= free_errors[free_errors.size() / 2] + 1e-9);
  CHECK(continued_errors[continued_errors.size() * 9 / 10] <= 5.0);
}
