// smart-trocar eval prior-seg: the figures of issue 13 part 2 on rendered laparoscope scenes with ground
// truth. Segmentation with the kinematic prior displaced by up to 20 px and 10 degrees: Dice median, the
// displacement left after the alignment (at the tip), frames per second on one thread. Stereo tissue depth
// at 100 mm with a 5 mm baseline, for an ideal rig and one toed in and tilted (offset and rows to
// correct): depth error in the tip sphere, a 2 mm indentation detected, none without one.
// --png DIR writes overlays of the first three frames of each method.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/segmentation/prior_segmenter.h"
#include "vision/segmentation/segmentation_scenes.h"
#include "vision/timing/thread_cpu_clock.h"
#include "vision/tissue/tissue_evaluation.h"

namespace {

namespace fs = std::filesystem;
using st::analytics::Median;
using st::analytics::Percentile;
constexpr double kPi = 3.14159265358979323846;

void Outline(cv::Mat& image, const cv::Mat& mask, const cv::Scalar& colour, int thickness) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(image, contours, -1, colour, thickness, cv::LINE_AA);
}

// The frame with the segmentation filled in blue, the truth outlined green, the prior as displaced red
// and as aligned yellow.
cv::Mat SegmentationPicture(const st::vision::SegmentationScene& s, const st::vision::PriorSegmentation& r) {
  cv::Mat out = s.frame.image.clone();
  cv::Mat blue(out.size(), CV_8UC3, cv::Scalar(255, 80, 0));
  cv::Mat blended;
  cv::addWeighted(out, 0.55, blue, 0.45, 0, blended);
  blended.copyTo(out, r.mask);
  Outline(out, s.frame.mask > 0, cv::Scalar(0, 255, 0), 2);
  Outline(out, r.prior, cv::Scalar(0, 0, 255), 1);
  Outline(out, r.aligned_prior, cv::Scalar(0, 255, 255), 1);
  return out;
}

// Left: the hovering frame with its tip-sphere depth (colour: 5 mm in front of to 5 mm behind the tip's
// depth); right: the depth increase from hovering to pressing (0 to 3 mm).
cv::Mat TissuePicture(const st::vision::TissueFrame& hover, const st::vision::TissueFrame& pressed, const st::vision::TipDepthMap& a,
                      const st::vision::TipDepthMap& b) {
  auto paint = [](const cv::Mat& base, const cv::Mat& values, const cv::Rect& roi, double lo, double hi) {
    cv::Mat out = base.clone();
    cv::Mat v8(values.size(), CV_8U, cv::Scalar(0)), valid = values == values;
    values.convertTo(v8, CV_8U, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
    cv::Mat colour;
    cv::applyColorMap(v8, colour, cv::COLORMAP_JET);
    colour(roi).copyTo(out(roi), valid(roi));
    return out;
  };
  const double z0 = a.median_depth_mm.value_or(100.0);
  cv::Mat left = paint(hover.pair.left.image, a.depth_mm, a.region, z0 - 5, z0 + 5);
  cv::Mat dz = b.depth_mm - a.depth_mm;
  cv::Mat right = paint(pressed.pair.left.image, dz, a.region, 0.0, 3.0);
  for (cv::Mat* m : {&left, &right})
    cv::circle(*m, cv::Point(static_cast<int>(a.centre_px.x()), static_cast<int>(a.centre_px.y())), static_cast<int>(a.radius_px), cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  cv::Mat both;
  cv::hconcat(left, right, both);
  return both;
}

nlohmann::json Stats(const std::vector<double>& v) {
  return {{"median", Median(v)}, {"p10", Percentile(v, 10)}, {"p90", Percentile(v, 90)}, {"max", *std::max_element(v.begin(), v.end())}};
}

nlohmann::json Segmentation(int frames, std::uint64_t seed, const fs::path& png) {
  st::vision::SegmentationSceneOptions scene;
  scene.seed = seed;
  const st::vision::SegmentationScenes scenes(scene);
  const st::vision::PriorSegmenter segmenter(scenes.camera(), st::vision::PriorSegmenterOptions{});
  std::vector<double> dice, dice_prior, dice_aligned, tip_px, rotation_error_deg, ms;
  int within_2px = 0;
  for (int i = 0; i < frames; ++i) {
    const auto s = scenes.Make(i);
    const double t0 = st::vision::ThreadCpuMs();
    const auto r = segmenter.Segment(s.frame.image, s.displaced);
    ms.push_back(st::vision::ThreadCpuMs() - t0);
    const cv::Mat truth = s.frame.mask > 0;
    dice.push_back(st::vision::Dice(r.mask, truth));
    dice_prior.push_back(st::vision::Dice(r.prior, truth));
    dice_aligned.push_back(st::vision::Dice(r.aligned_prior, truth));
    const auto& cam = scenes.camera();
    const Eigen::Vector2d tip_truth = cam.project(s.truth.tip_in_camera), tip_prior = cam.project(s.displaced.tip_in_camera);
    tip_px.push_back((r.alignment.Apply(tip_prior) - tip_truth).norm());
    within_2px += tip_px.back() <= 2.0;
    // The image direction of the shaft's first 20 mm, truth against the aligned prior.
    const Eigen::Vector2d dir_truth = cam.project(s.truth.tip_in_camera + 20.0 * s.truth.axis_in_camera.normalized()) - tip_truth;
    const Eigen::Vector2d dir_aligned =
        r.alignment.Apply(cam.project(s.displaced.tip_in_camera + 20.0 * s.displaced.axis_in_camera.normalized())) - r.alignment.Apply(tip_prior);
    double a = std::atan2(dir_aligned.y(), dir_aligned.x()) - std::atan2(dir_truth.y(), dir_truth.x());
    a = std::remainder(a, 2 * kPi);
    rotation_error_deg.push_back(std::abs(a) * 180.0 / kPi);
    if (!png.empty() && i < 3) cv::imwrite((png / ("prior_seg_" + std::to_string(i) + ".png")).string(), SegmentationPicture(s, r));
  }
  return {{"frames", frames},
          {"displacement", {{"max_shift_px", scene.max_shift_px}, {"max_rotation_deg", scene.max_rotation_rad * 180.0 / kPi}}},
          {"dice", Stats(dice)},
          {"dice_prior_as_displaced", Stats(dice_prior)},
          {"dice_aligned_prior_alone", Stats(dice_aligned)},
          {"tip_error_after_alignment_px", Stats(tip_px)},
          {"frames_tip_within_2px", within_2px},
          {"shaft_direction_error_deg", Stats(rotation_error_deg)},
          {"ms_per_frame_single_thread", Stats(ms)},
          {"fps_at_median", 1000.0 / Median(ms)}};
}

// refine = false: SGBM + WLS + offset alone (the published pipeline), the baseline of the refinement.
nlohmann::json Tissue(const std::string& name, double toe_in_rad, double row_tilt_rad, int points, std::uint64_t seed, bool refine, const fs::path& png) {
  st::vision::TissueEvaluationOptions o;
  o.disparity.refine = refine;
  o.scene.toe_in_rad = toe_in_rad;
  o.scene.row_tilt_rad = row_tilt_rad;
  o.scene.seed = seed;
  o.contact_points = points;
  const auto e = st::vision::EvaluateTissueDepth(o, [&](int i, const auto& hover, const auto& pressed, const auto& a, const auto& b) {
    if (!png.empty() && i < 3) cv::imwrite((png / ("tissue_" + name + "_" + std::to_string(i) + ".png")).string(), TissuePicture(hover, pressed, a, b));
  });
  std::vector<double> frame_error, pressed_mm, unpressed_mm, ms;
  int detected = 0, false_detected = 0, measured = 0;
  for (const auto& c : e.contacts) {
    frame_error.push_back(c.median_error_mm);
    ms.push_back(c.ms_per_frame);
    if (c.pressed.measured && c.unpressed.measured) ++measured;
    pressed_mm.push_back(c.pressed.indentation_mm);
    unpressed_mm.push_back(c.unpressed.indentation_mm);
    detected += c.pressed.detected;
    false_detected += c.unpressed.detected;
  }
  if (e.contacts.empty()) throw std::runtime_error("tissue evaluation: no contact point gave a depth map");
  const double fx = st::vision::TissueScenes(o.scene).camera().fx;
  return {{"rig", {{"baseline_mm", o.scene.baseline_mm}, {"tissue_depth_mm", o.scene.tissue_depth_mm}, {"toe_in_deg", toe_in_rad * 180 / kPi}, {"row_tilt_deg", row_tilt_rad * 180 / kPi}}},
          {"rectification", {{"measured", e.rectification.measured}, {"vertical_offset_px", e.rectification.vertical_offset_px}, {"expected_px", fx * std::tan(row_tilt_rad)},
                             {"spread_px", e.rectification.spread_px}, {"matches", e.rectification.matches}}},
          {"disparity_offset", {{"offset_px", e.offset.offset_px}, {"geometric_px", -fx * std::tan(toe_in_rad)}, {"spread_px", e.offset.spread_px}, {"points", e.offset.points}}},
          {"contact_points", e.contacts.size()},
          {"depth_error_mm", {{"pooled_median", e.pooled_median_error_mm}, {"per_frame_median", Stats(frame_error)}}},
          {"indentation", {{"press_mm", o.press_mm}, {"threshold_floor_mm", o.indentation.threshold_mm}, {"threshold_noise_k", o.indentation.noise_k}, {"measured_pairs", measured},
                           {"detected", detected}, {"pressed_mm", Stats(pressed_mm)},
                           {"false_detected_without_press", false_detected}, {"unpressed_mm", Stats(unpressed_mm)}}},
          {"ms_per_depth_frame_single_thread", Stats(ms)}};
}

int EvalPriorSeg(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval prior-seg [--frames N] [--contacts N] [--seed S] [--png DIR]",
                     "Kinematic-prior segmentation (Dice, alignment, speed) and stereo tissue depth and indentation on\n"
                     "rendered laparoscope scenes with ground truth; prints JSON.");
  args.option("frames", "N", "segmentation frames", "60").option("contacts", "N", "tissue contact points per rig", "12")
      .option("seed", "S", "scene seed", "1").option("png", "DIR", "write overlays of three frames per method here");
  args.parse(argv);
  const int frames = static_cast<int>(args.get_int("frames")), contacts = static_cast<int>(args.get_int("contacts"));
  if (frames < 3 || contacts < 1) throw st::cli::UsageError("--frames must be at least 3 and --contacts at least 1");
  const auto seed = static_cast<std::uint64_t>(args.get_int("seed"));
  fs::path png;
  if (args.has("png")) {
    png = args.get("png");
    fs::create_directories(png);
  }
  cv::setNumThreads(1);
  nlohmann::json out;
  out["segmentation"] = Segmentation(frames, seed, png);
  out["tissue_ideal_rig"] = Tissue("ideal", 0.0, 0.0, contacts, seed + 2, true, png);
  out["tissue_ideal_rig_sgbm_only"] = Tissue("ideal_sgbm", 0.0, 0.0, contacts, seed + 2, false, fs::path());
  // A toe-in of 0.3 degrees (the right camera turned about +y: measured disparities ~2.4 px too large, so
  // the offset to add is -f tan(0.3 deg)) and a tilt of 0.2 degrees (~1.6 px of rows).
  out["tissue_misaligned_rig"] = Tissue("misaligned", 0.3 * kPi / 180.0, 0.2 * kPi / 180.0, contacts, seed + 2, true, png);
  out["tissue_misaligned_rig_sgbm_only"] = Tissue("misaligned_sgbm", 0.3 * kPi / 180.0, 0.2 * kPi / 180.0, contacts, seed + 2, false, fs::path());
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalPriorSeg("eval", "prior-seg", "kinematic-prior segmentation and stereo tissue depth on rendered scenes", EvalPriorSeg);

}  // namespace
