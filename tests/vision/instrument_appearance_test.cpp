// Instrument appearance of the laparoscope renderer (the toy grasper by default, a Maryland dissector, random
// appearances for training), and the dead-border guard of the part candidates for real video.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_truth.h"
#include "vision/forceps/hog_field.h"
#include "vision/forceps/part_candidates.h"

using namespace st::vision;

namespace {

LaparoscopeFrameSpec OneInstrument(const InstrumentAppearance& look) {
  LaparoscopeFrameSpec spec;
  LaparoscopeInstrument ins;
  ins.tip_in_scene = {0, 0, 75};
  ins.axis_in_scene = {1, -0.4, -0.7};
  ins.jaw_opening_rad = 0.5;
  ins.appearance = look;
  spec.instruments = {ins};
  return spec;
}

// Mean grey of the instrument's pixels (mask == 1) within radius_px of px.
double MeanGreyNear(const LaparoscopeFrame& f, const Eigen::Vector2d& px, double radius_px) {
  cv::Mat grey;
  cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
  double sum = 0;
  int n = 0;
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x)
      if (f.mask.at<uchar>(y, x) == 1 && (Eigen::Vector2d(x, y) - px).norm() <= radius_px) sum += grey.at<uchar>(y, x), ++n;
  return n ? sum / n : -1;
}

}  // namespace

TEST_CASE("default appearance is the toy grasper, a realistic one changes only the instrument", "[vision][render]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  const LaparoscopeFrame toy = renderer.Render(OneInstrument(InstrumentAppearance{}));
  const LaparoscopeFrame named = renderer.Render(OneInstrument(ToyGrasperAppearance()));
  CHECK(cv::norm(toy.image, named.image, cv::NORM_INF) == 0);
  const LaparoscopeFrame real = renderer.Render(OneInstrument(MarylandDissectorAppearance()));
  // Tissue far from the instrument (outside both masks dilated by a few px of edge blur) is untouched.
  cv::Mat near;
  cv::dilate(cv::Mat((toy.mask > 0) | (real.mask > 0)), near, cv::Mat::ones(9, 9, CV_8U));
  cv::Mat diff;
  cv::absdiff(toy.image, real.image, diff);
  cv::Mat far_diff;
  diff.copyTo(far_diff, ~near);
  CHECK(cv::norm(far_diff, cv::NORM_INF) == 0);
  // Tapered jaws and clevis cover fewer pixels than the toy's jaws and shaft, and the clevis is steel: brighter
  // than the blue-grey shaft behind it (both have a highlight along their middle).
  CHECK(real.instruments[0].mask_pixels < toy.instruments[0].mask_pixels);
  const ForcepsTruth t = ComputeForcepsTruth(camera, Eigen::Isometry3d::Identity(), OneInstrument({}).instruments[0]);
  const Eigen::Vector3d axis = (t.shaft_point_in_camera - t.joint_in_camera).normalized();
  const Eigen::Vector2d clevis_px = camera.project(t.joint_in_camera + 3.0 * axis), shaft_px = camera.project(t.joint_in_camera + 14.0 * axis);
  CHECK(MeanGreyNear(real, clevis_px, 6) > MeanGreyNear(real, shaft_px, 6) + 30);
}

TEST_CASE("tapered capsule: the jaw is narrower at the tip than at the joint", "[vision][render]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  InstrumentAppearance look;
  look.jaw_radius_at_joint = 0.5;
  look.jaw_radius_at_tip = 0.15;
  LaparoscopeFrameSpec spec = OneInstrument(look);
  spec.instruments[0].jaw_opening_rad = 1.2;  // jaws well apart
  spec.instruments[0].axis_in_scene = {1, 0, -0.25};
  const LaparoscopeFrame f = renderer.Render(spec);
  const ForcepsTruth t = ComputeForcepsTruth(camera, Eigen::Isometry3d::Identity(), spec.instruments[0]);
  // Mask width across the jaw at 25 % and 85 % of the way from the joint to a tip.
  const auto width = [&](double share) {
    const Eigen::Vector2d a = t.joint_px + share * (t.left_tip_px - t.joint_px);
    const Eigen::Vector2d n = Eigen::Vector2d(-(t.left_tip_px - t.joint_px).y(), (t.left_tip_px - t.joint_px).x()).normalized();
    int w = 0;
    for (double s = -10; s <= 10; s += 0.25) {
      const Eigen::Vector2d p = a + s * n;
      w += f.mask.at<uchar>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x()))) == 1 ? 1 : 0;
    }
    return 0.25 * w;
  };
  const double joint_side = width(0.25), tip_side = width(0.85);
  // Radius 1.03 vs 0.51 mm at ~75 mm (fx 457 px): ~12.6 px vs ~6.2 px across.
  CHECK(joint_side > 1.5 * tip_side);
  CHECK(tip_side > 2.0);
}

TEST_CASE("randomised training frames keep every part in view and valid appearances", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const InstrumentRandomisation r;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 30; ++k) {
    const LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera, 30.0, 0.0, r);
    const auto& ins = spec.instruments.front();
    CHECK(ins.Check().empty());
    CHECK(ins.jaw_length_mm >= r.jaw_length_mm[0]);
    CHECK(ins.jaw_length_mm <= r.jaw_length_mm[1]);
    CHECK(ins.appearance.jaw_radius_at_tip <= ins.appearance.jaw_radius_at_joint);
    CHECK(spec.imaging.Check().empty());
    CHECK(ComputeForcepsTruth(camera, spec.scene_from_camera, ins).all_in_image);
  }
  // Appearances by name; the random one is a function of its seed.
  CHECK(ForcepsAppearance("toy", 1).jaw_radius_at_tip == InstrumentAppearance{}.jaw_radius_at_tip);
  CHECK(ForcepsAppearance("random", 4).shaft_level == ForcepsAppearance("random", 4).shaft_level);
  CHECK(ForcepsAppearance("random", 4).shaft_level != ForcepsAppearance("random", 5).shaft_level);
  CHECK_THROWS_AS(ForcepsAppearance("chrome", 1), std::invalid_argument);
}

TEST_CASE("dead border: a black video band is found and its patches gated, rendered frames have none", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  // A rendered frame whose black shaft crosses the left edge: no band.
  LaparoscopeFrameSpec spec = OneInstrument({});
  spec.instruments[0].tip_in_scene = {-20, 0, 75};
  spec.instruments[0].axis_in_scene = {-1, 0.05, -0.3};
  spec.instruments[0].appearance.shaft_level = 20;
  const LaparoscopeFrame rendered = renderer.Render(spec);
  CHECK(VideoContentRect(rendered.image) == cv::Rect(0, 0, camera.width, camera.height));
  // The same frame framed as a capture: 6 px of video black (levels 20-40) left and right, 3 px top.
  cv::Mat framed = rendered.image.clone();
  cv::Mat noise(framed.size(), CV_8UC3);
  cv::randu(noise, cv::Scalar::all(20), cv::Scalar::all(41));
  noise(cv::Rect(0, 0, 6, framed.rows)).copyTo(framed(cv::Rect(0, 0, 6, framed.rows)));
  noise(cv::Rect(framed.cols - 6, 0, 6, framed.rows)).copyTo(framed(cv::Rect(framed.cols - 6, 0, 6, framed.rows)));
  noise(cv::Rect(0, 0, framed.cols, 3)).copyTo(framed(cv::Rect(0, 0, framed.cols, 3)));
  const cv::Rect content = VideoContentRect(framed);
  CHECK(content == cv::Rect(7, 4, camera.width - 14, camera.height - 4));
  cv::Mat grey;
  cv::cvtColor(framed, grey, cv::COLOR_BGR2GRAY);
  const HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
  ColourGateOptions no_colour;
  no_colour.max_red_minus_green = 0;
  const cv::Mat gate = InstrumentColourGate(framed, field, no_colour);
  for (int j = field.j0(); j < field.j1(); ++j)
    for (int i = field.i0(); i < field.i1(); ++i) {
      const int x = HogField::kGrid * i, y = HogField::kGrid * j;
      // Open iff the 50 px patch lies inside the content on the banded sides (the bottom keeps its edge).
      const bool open = x - 25 >= 7 && x + 25 <= camera.width - 7 && y - 25 >= 4;
      CHECK((gate.at<uchar>(j - field.j0(), i - field.i0()) != 0) == open);
    }
  ColourGateOptions off = no_colour;
  off.dead_border.enabled = false;
  CHECK(cv::countNonZero(InstrumentColourGate(framed, field, off)) == (field.i1() - field.i0()) * (field.j1() - field.j0()));
}

TEST_CASE("colour gate: open at a tapered jaw's tip of tinted steel, shut on the tissue", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(5));
  LaparoscopeFrameSpec spec = OneInstrument(MarylandDissectorAppearance());
  spec.instruments[0].jaw_opening_rad = 0.8;
  spec.imaging.blur_sigma_px = 0.7;
  spec.imaging.noise_sigma = 3.0;
  const LaparoscopeFrame f = renderer.Render(spec);
  const ForcepsTruth t = ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments[0]);
  cv::Mat grey;
  cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
  const HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
  const cv::Mat gate = InstrumentColourGate(f.image, field);
  for (const Eigen::Vector2d& tip : {t.left_tip_px, t.right_tip_px}) {
    // Some grid point within one grid step of the tip is evaluated.
    bool open = false;
    for (int j = field.j0(); j < field.j1(); ++j)
      for (int i = field.i0(); i < field.i1(); ++i)
        if ((Eigen::Vector2d(HogField::kGrid * i, HogField::kGrid * j) - tip).norm() <= HogField::kGrid && gate.at<uchar>(j - field.j0(), i - field.i0()))
          open = true;
    CHECK(open);
  }
  cv::Mat near;
  cv::dilate(f.mask > 0, near, cv::Mat::ones(15, 15, CV_8U));
  int tissue = 0, tissue_open = 0;
  for (int j = field.j0(); j < field.j1(); ++j)
    for (int i = field.i0(); i < field.i1(); ++i) {
      const int x = std::min(HogField::kGrid * i, grey.cols - 1), y = std::min(HogField::kGrid * j, grey.rows - 1);
      if (near.at<uchar>(y, x)) continue;
      ++tissue;
      tissue_open += gate.at<uchar>(j - field.j0(), i - field.i0()) ? 1 : 0;
    }
  // The tissue's wet highlights are white and pass by design (a few per cent of the tissue).
  CHECK(tissue_open < 0.1 * tissue);
}
