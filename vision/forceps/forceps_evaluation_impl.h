// The template part of forceps_evaluation.h.
#pragma once
#include <algorithm>

namespace st::vision {

template <typename Callback>
ForcepsSequenceFigures RunForcepsSequence(const LaparoscopeRenderer& renderer, const std::vector<ForcepsSequenceFrame>& sequence,
                                          ForcepsTracker& tracker, Callback&& frame_callback) {
  tracker.reset();
  ForcepsSequenceFigures fig;
  // Frames in view since the return from a withdrawal, while not yet re-acquired (-1: not waiting). Only
  // frames with every part in view count: an instrument that returns and slips partly out of the view
  // again cannot be re-acquired (nor scored) while it is out.
  int waiting = -1, joint_waiting = -1;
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
    if (was_away && frame.truth.all_in_image && waiting < 0) waiting = joint_waiting = 0;
    if (joint_waiting >= 0 && frame.truth.all_in_image) {
      if (score.found && score.joint_error_px <= 0.5 * score.jaw_px) {
        fig.reacquisition_joint_frames.push_back(joint_waiting);
        joint_waiting = -1;
      } else {
        ++joint_waiting;
      }
    }
    if (waiting >= 0 && frame.truth.all_in_image) {
      if (score.both_tips_within) {
        fig.reacquisition_frames.push_back(waiting);
        waiting = -1;
        was_away = false;
      } else {
        ++waiting;
      }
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
  if (waiting >= 0) fig.reacquisition_frames.push_back(-1);
  if (joint_waiting >= 0) fig.reacquisition_joint_frames.push_back(-1);
  return fig;
}

}  // namespace st::vision
