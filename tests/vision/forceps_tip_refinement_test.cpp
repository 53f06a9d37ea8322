// The tip refinement (vision/forceps/tip_refinement.h): a tip hypothesis part-way along its jaw walks to the
// jaw's end, and a tip lying over the other jaw (the shorter jaw of a pair seen near edge-on) stays where it
// is instead of walking along the other jaw to its end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <random>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/tip_refinement.h"

using namespace st::vision;

TEST_CASE("forceps tip refinement: a tip over the other jaw is told by the jaws' image width", "[vision][forceps]") {
  const Eigen::Vector2d joint(100, 100), long_tip(180, 100);  // 80 px jaw: half-width 0.094 x 80 = 7.5 px
  CHECK(TipOverOtherJaw(joint, Eigen::Vector2d(150, 103), long_tip, 0.094));
  CHECK(TipOverOtherJaw(joint, Eigen::Vector2d(150, -14.0 + 100), long_tip, 0.094));
  CHECK_FALSE(TipOverOtherJaw(joint, Eigen::Vector2d(150, 120), long_tip, 0.094));  // beside it: open jaws
  CHECK_FALSE(TipOverOtherJaw(joint, Eigen::Vector2d(185, 100), long_tip, 0.094));  // beyond its end
  CHECK_FALSE(TipOverOtherJaw(joint, Eigen::Vector2d(60, 100), long_tip, 0.094));   // behind the joint
  CHECK_FALSE(TipOverOtherJaw(joint, long_tip, long_tip, 0.094));                   // closed jaws: one tip
}

// Half the frames with the jaws rolled to within 25 degrees of edge-on (RandomForcepsFrame's edge_on_share),
// where one jaw's tip often lies over the other jaw. (Without the test for it, refinement moved the true tips
// of 42 of 560 frames of `eval forceps --seed 6` by more than 5 px, onto the other jaw's end.)
TEST_CASE("forceps tip refinement keeps true tips, and brings a tip back to its jaw's end unless it lies over the other jaw", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(61));
  std::mt19937_64 rng(17);
  int frames = 0, true_moved = 0, over = 0, pulled = 0, pulled_back = 0;
  for (int k = 0; k < 80; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera, 30.0, 0.5);
    const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front());
    const cv::Mat image = renderer.Render(spec).image;
    const PartPoints truth{t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px};
    ++frames;
    const PartPoints kept = RefineTips(image, truth);
    true_moved += std::max((kept.left - truth.left).norm(), (kept.right - truth.right).norm()) > 5.0 ? 1 : 0;
    // Each tip pulled a quarter of its jaw towards the joint (the forest firing part-way along the jaw): over
    // the other jaw when the jaws are closed or overlap in the image, else free to walk back.
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector2d tip = side == 0 ? truth.left : truth.right, other = side == 0 ? truth.right : truth.left;
      if ((tip - truth.joint).norm() < 30.0) continue;
      PartPoints moved = truth;
      (side == 0 ? moved.left : moved.right) = truth.joint + 0.75 * (tip - truth.joint);
      const Eigen::Vector2d start = side == 0 ? moved.left : moved.right;
      const PartPoints refined = RefineTips(image, moved);
      const Eigen::Vector2d end = side == 0 ? refined.left : refined.right;
      if (TipOverOtherJaw(truth.joint, start, other, TipRefinementOptions{}.half_width_per_length)) {
        ++over;
        CHECK((end - start).norm() < 1e-9);
      } else {
        ++pulled;
        pulled_back += (end - tip).norm() <= 4.0 ? 1 : 0;
      }
    }
  }
  WARN("tip refinement: true tips moved > 5 px in " << true_moved << "/" << frames << " frames; pulled tips back within 4 px "
                                                    << pulled_back << "/" << pulled << ", " << over << " left over the other jaw");
  CHECK(true_moved <= 0.05 * frames);
  REQUIRE(over >= 5);
  REQUIRE(pulled >= 20);
  CHECK(pulled_back >= 0.8 * pulled);
}

namespace {

// A jaw from joint to tip of pink steel (R - G 30, BGR by default) on red tissue (R - G 90), its radius tapering
// linearly from r_joint to r_tip px, blurred as video blurs it.
cv::Mat TaperedJawImage(const Eigen::Vector2d& joint, const Eigen::Vector2d& tip, double r_joint, double r_tip,
                        const cv::Vec3b& jaw_bgr = cv::Vec3b(90, 85, 115), const cv::Scalar& tissue_bgr = cv::Scalar(60, 70, 160),
                        const std::function<void(cv::Mat&)>& before_blur = {}) {
  cv::Mat image(200, 300, CV_8UC3, tissue_bgr);
  const Eigen::Vector2d axis = (tip - joint).normalized();
  const double len = (tip - joint).norm();
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const Eigen::Vector2d p(x, y);
      const double t = std::clamp((p - joint).dot(axis) / len, 0.0, 1.0);
      if ((p - (joint + t * len * axis)).norm() <= r_joint + t * (r_tip - r_joint)) image.at<cv::Vec3b>(y, x) = jaw_bgr;
    }
  if (before_blur) before_blur(image);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

}  // namespace

// A dissector's tapered jaw of pink steel (R - G 30, above the fixed limit of 28) on red tissue: the walk
// against the level between the two reaches the tip; the fixed limit reads the whole jaw as tissue and
// leaves the hypothesis part-way along it.
TEST_CASE("forceps tip refinement walks a tapered pink jaw to its tip against its own tissue level", "[vision][forceps]") {
  const Eigen::Vector2d joint(50, 100), tip(200, 100);
  const double r_joint = 6.0, r_tip = 1.5;  // px: a Maryland jaw tapers to a third at its tip
  const double len = (tip - joint).norm();
  const cv::Mat image = TaperedJawImage(joint, tip, r_joint, r_tip);
  const PartPoints start{joint + 0.75 * (tip - joint), Eigen::Vector2d(120, 160), joint, Eigen::Vector2d(0, 100)};
  TipRefinementOptions options;
  options.tip_radius_per_length = r_tip / len;
  const PartPoints refined = RefineTips(image, start, options);
  CHECK((refined.left - tip).norm() <= 3.0);
  options.adaptive_level = false;
  CHECK((RefineTips(image, start, options).left - tip).norm() > 20.0);
}

// The same tapered jaw with the hypothesis 2.5 px beside its centre line (the forest places a tip to a 5 px
// grid cell): the straight walk from the joint through it leaves the jaw where the jaw narrows below its
// offset, the walk that keeps to the jaw's least red pixels reaches the tip.
TEST_CASE("forceps tip refinement keeps to a tapered jaw's centre when the hypothesis lies beside it", "[vision][forceps]") {
  const Eigen::Vector2d joint(50, 100), tip(200, 100);
  const double r_tip = 1.5, len = (tip - joint).norm();
  const cv::Mat image = TaperedJawImage(joint, tip, 6.0, r_tip);
  for (double side : {-2.5, 2.5}) {
    const PartPoints start{joint + 0.75 * (tip - joint) + Eigen::Vector2d(0, side), Eigen::Vector2d(120, 160), joint, Eigen::Vector2d(0, 100)};
    TipRefinementOptions options;
    options.tip_radius_per_length = r_tip / len;
    CHECK((RefineTips(image, start, options).left - tip).norm() <= 3.0);
    options.ridge_step_px = 0;
    CHECK((RefineTips(image, start, options).left - tip).norm() > 10.0);
  }
}

// A grey steel jaw on yellow tissue (fat: R - G 35) with a pale yellow highlight (R - G 0) just beyond its
// tip: R - G reads the highlight as steel and the walk runs on over it; the chroma (steel 10, highlight 71,
// tissue 115) stops at the tip.
TEST_CASE("forceps tip refinement stops at a jaw's tip before a yellow highlight of the tissue", "[vision][forceps]") {
  const Eigen::Vector2d joint(50, 100), tip(150, 100);
  const double r_tip = 1.5, len = (tip - joint).norm();
  const cv::Mat image = TaperedJawImage(joint, tip, 5.0, r_tip, cv::Vec3b(205, 210, 215), cv::Scalar(75, 155, 190),
                                        [&](cv::Mat& m) { cv::circle(m, cv::Point(160, 100), 7, cv::Scalar(184, 255, 255), cv::FILLED); });
  const PartPoints start{joint + 0.75 * (tip - joint), Eigen::Vector2d(120, 160), joint, Eigen::Vector2d(0, 100)};
  TipRefinementOptions options;
  options.tip_radius_per_length = r_tip / len;
  options.chroma_walk = true;
  CHECK((RefineTips(image, start, options).left - tip).norm() <= 3.0);
  options.chroma_walk = false;
  CHECK((RefineTips(image, start, options).left - tip).norm() > 8.0);
}
