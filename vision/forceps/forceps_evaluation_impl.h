// The template part of forceps_evaluation.h.
#pragma once
#include <algorithm>

namespace st::vision {

template <typename Callback>
ForcepsSequenceFigures RunForcepsSequence(const LaparoscopeRenderer& renderer, const std::vector<ForcepsSequenceFrame>& sequence,
                                          ForcepsTracker& tracker, Callback&& frame_callback) {
  tracker.reset();
  ForcepsSequenceFigures fig;
  int returned_at = -1;  // first frame back in view after a withdrawal, while not yet re-acquired
  int joint_returned_at = -1;
  bool was_away = false;
  for (size_t f = 0; f < sequence.size(); ++f) {
    const auto& frame = sequence[f];
    const LaparoscopeFrame rendered = renderer.Render(frame.spec);
    const double t0 = ThreadCpuMs();
    const ForcepsPose pose = tracker.track(rendered.image);
    fig.ms_per_frame.push_back(ThreadCpuMs() - t0);
    ++fig.frames;
    const ForcepsFrameScore score = ScoreForcepsFrame(pose, frame.truth);
    if (!frame.truth.any_in_image) {
      ++fig.withdrawn_frames;
      if (pose.status == ForcepsStatus::kLost) ++fig.withdrawn_reported_lost;
    }
    if (frame.away && !frame.truth.any_in_image) was_away = true;
    if (was_away && frame.truth.all_in_image && returned_at < 0) returned_at = joint_returned_at = static_cast<int>(f);
    if (joint_returned_at >= 0 && score.found && score.joint_error_px <= 0.5 * score.jaw_px) {
      fig.reacquisition_joint_frames.push_back(static_cast<int>(f) - joint_returned_at);
      joint_returned_at = -1;
    }
    if (returned_at >= 0 && score.both_tips_within) {
      fig.reacquisition_frames.push_back(static_cast<int>(f) - returned_at);
      returned_at = -1;
      was_away = false;
    }
    if (score.scored && !frame.away) {
      ++fig.scored;
      fig.found += score.found ? 1 : 0;
      fig.both_tips_within += score.both_tips_within ? 1 : 0;
      fig.pcp_correct += score.pcp_correct;
      fig.tip_error_px.push_back(std::max(score.left_error_px, score.right_error_px));
      if (score.found) {
        fig.opening_error_deg.push_back(score.opening_error_deg);
        fig.shaft_angle_error_deg.push_back(score.shaft_angle_error_deg);
      }
    }
    frame_callback(static_cast<int>(f), rendered, pose, score);
  }
  if (returned_at >= 0) fig.reacquisition_frames.push_back(-1);
  if (joint_returned_at >= 0) fig.reacquisition_joint_frames.push_back(-1);
  return fig;
}

}  // namespace st::vision
