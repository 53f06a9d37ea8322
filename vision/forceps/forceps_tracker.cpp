#include "vision/forceps/forceps_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string ForcepsTrackerOptions::Check() const {
  if (auto e = camera.Check(); !e.empty()) return "camera: " + e;
  if (auto e = candidates.Check(); !e.empty()) return "candidates: " + e;
  if (auto e = colour_gate.Check(); !e.empty()) return "colour gate: " + e;
  if (auto e = connectivity.Check(); !e.empty()) return "connectivity: " + e;
  if (auto e = crf.Check(); !e.empty()) return "crf: " + e;
  if (auto e = opening.Check(); !e.empty()) return "opening: " + e;
  if (auto e = tip_refinement.Check(); !e.empty()) return "tip refinement: " + e;
  if (!(max_opening_fit_rms_px > 0)) return "max_opening_fit_rms_px must be positive";
  if (!(roi_jaw_lengths > 1 && min_roi_px > 50)) return "roi_jaw_lengths must exceed 1 and min_roi_px 50";
  if (!(min_rotation >= 0 && min_rotation < 1 && min_confidence >= 0 && min_confidence < 1)) return "min_rotation and min_confidence must be in [0, 1)";
  return "";
}

ForcepsTracker::ForcepsTracker(std::shared_ptr<const ForcepsModel> model, ForcepsTrackerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  if (!model_ || !model_->forest) throw std::invalid_argument("forceps tracker: no trained model");
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("forceps tracker: " + e);
}

ForcepsPose ForcepsTracker::Detect(const cv::Mat& image, const cv::Mat& grey, const cv::Rect& roi, const std::optional<PartPoints>& previous) const {
  ForcepsPose pose;
  pose.roi = roi;
  const HogField field(grey, roi);
  const cv::Mat gate = image.channels() == 3 ? InstrumentColourGate(image, field, options_.colour_gate) : cv::Mat();
  const PartCandidates candidates = FindPartCandidates(field, *model_->forest, gate, options_.candidates);
  pose.patches = candidates.patches_evaluated;
  for (const auto& t : candidates.tips) pose.tip_hypotheses.push_back(t.px);
  // Edges for the connectivity: the region plus the reach of a jaw beyond it.
  const int pad = 40;
  const EdgeMap edges(grey, cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad), options_.connectivity);
  const auto best = InferForcepsPose(candidates, edges, model_->priors, std::max(roi.width, roi.height), previous, options_.crf);
  if (!best) return pose;
  pose.parts = image.channels() == 3 ? RefineTips(image, best->parts, options_.tip_refinement) : best->parts;
  const Eigen::Vector2d d = best->parts.shaft - best->parts.joint;
  pose.shaft_angle_rad = std::atan2(d.y(), d.x());
  const Eigen::Vector2d theta = PartAngles(best->parts);
  pose.image_opening_rad = std::abs(theta[1] - theta[0]);
  pose.opening_rad = pose.image_opening_rad;
  pose.confidence = best->shape * best->consistency * (best->unary[0] + best->unary[1] + best->unary[2]) / 3.0;
  pose.status = best->shape >= options_.min_rotation && best->consistency >= 1.0 && pose.confidence >= options_.min_confidence
                    ? ForcepsStatus::kOk
                    : ForcepsStatus::kLost;
  return pose;
}

ForcepsPose ForcepsTracker::track(const cv::Mat& image) {
  if (image.empty() || image.cols != options_.camera.width || image.rows != options_.camera.height)
    throw std::invalid_argument("forceps tracker: the image must be " + std::to_string(options_.camera.width) + "x" +
                                std::to_string(options_.camera.height));
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.type() == CV_8U) grey = image;
  else throw std::invalid_argument("forceps tracker: the image must be 8-bit BGR or grey");
  const cv::Rect full(0, 0, grey.cols, grey.rows);
  ForcepsPose pose;
  bool done = false;
  if (last_) {
    const PartPoints& p = last_->parts;
    const double jaw = std::max((p.left - p.joint).norm(), (p.right - p.joint).norm());
    const double side = std::max(options_.min_roi_px, options_.roi_jaw_lengths * jaw);
    const cv::Rect roi = cv::Rect(static_cast<int>(p.joint.x() - 0.5 * side), static_cast<int>(p.joint.y() - 0.5 * side),
                                  static_cast<int>(side), static_cast<int>(side)) & full;
    if (!roi.empty()) {
      pose = Detect(image, grey, roi, last_->parts);
      done = pose.status == ForcepsStatus::kOk;
    }
  }
  if (!done) {
    pose = Detect(image, grey, full, std::nullopt);
    pose.full_frame = true;
  }
  if (pose.status == ForcepsStatus::kOk) {
    const auto fit = FitForcepsOpening(image, options_.camera, pose.parts, options_.opening);
    if (fit && fit->rms_px <= options_.max_opening_fit_rms_px) pose.opening_rad = fit->opening_rad;
    last_ = pose;
  } else {
    last_.reset();
  }
  return pose;
}

}  // namespace st::vision
