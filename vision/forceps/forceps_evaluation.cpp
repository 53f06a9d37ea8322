#include "vision/forceps/forceps_evaluation.h"

#include <cmath>

namespace st::vision {

ForcepsFrameScore ScoreForcepsFrame(const ForcepsPose& pose, const ForcepsTruth& truth, double tip_tolerance_px, double pcp_alpha) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  ForcepsFrameScore s;
  s.scored = truth.all_in_image;
  s.found = pose.status == ForcepsStatus::kOk;
  s.jaw_px = 0.5 * ((truth.left_tip_px - truth.joint_px).norm() + (truth.right_tip_px - truth.joint_px).norm());
  if (!s.scored || !s.found) return s;
  const PartPoints& p = pose.parts;
  s.left_error_px = (p.left - truth.left_tip_px).norm();
  s.right_error_px = (p.right - truth.right_tip_px).norm();
  s.joint_error_px = (p.joint - truth.joint_px).norm();
  s.both_tips_within = s.left_error_px <= tip_tolerance_px && s.right_error_px <= tip_tolerance_px;
  const double jl = (truth.left_tip_px - truth.joint_px).norm(), jr = (truth.right_tip_px - truth.joint_px).norm();
  s.pcp_correct = (s.joint_error_px <= pcp_alpha * jl && s.left_error_px <= pcp_alpha * jl ? 1 : 0) +
                  (s.joint_error_px <= pcp_alpha * jr && s.right_error_px <= pcp_alpha * jr ? 1 : 0);
  s.opening_error_deg = std::abs(pose.opening_rad - truth.opening_rad) * kDeg;
  const Eigen::Vector2d d = truth.shaft_point_px - truth.joint_px;
  double e = std::abs(pose.shaft_angle_rad - std::atan2(d.y(), d.x()));
  if (e > 3.14159265358979323846) e = 2 * 3.14159265358979323846 - e;
  s.shaft_angle_error_deg = e * kDeg;
  return s;
}

void ForcepsSequenceFigures::Add(const ForcepsSequenceFigures& o) {
  frames += o.frames, scored += o.scored, found += o.found, both_tips_within += o.both_tips_within, pcp_correct += o.pcp_correct;
  withdrawn_frames += o.withdrawn_frames, withdrawn_reported_lost += o.withdrawn_reported_lost;
  opening_error_deg.insert(opening_error_deg.end(), o.opening_error_deg.begin(), o.opening_error_deg.end());
  shaft_angle_error_deg.insert(shaft_angle_error_deg.end(), o.shaft_angle_error_deg.begin(), o.shaft_angle_error_deg.end());
  tip_error_px.insert(tip_error_px.end(), o.tip_error_px.begin(), o.tip_error_px.end());
  ms_per_frame.insert(ms_per_frame.end(), o.ms_per_frame.begin(), o.ms_per_frame.end());
  reacquisition_frames.insert(reacquisition_frames.end(), o.reacquisition_frames.begin(), o.reacquisition_frames.end());
  reacquisition_joint_frames.insert(reacquisition_joint_frames.end(), o.reacquisition_joint_frames.begin(), o.reacquisition_joint_frames.end());
}

ForcepsSequenceFigures RunForcepsSequence(const LaparoscopeRenderer& renderer, const std::vector<ForcepsSequenceFrame>& sequence,
                                          ForcepsTracker& tracker) {
  return RunForcepsSequence(renderer, sequence, tracker, [](int, const LaparoscopeFrame&, const ForcepsPose&, const ForcepsFrameScore&) {});
}

}  // namespace st::vision
