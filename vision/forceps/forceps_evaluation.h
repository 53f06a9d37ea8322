// Scoring of forceps poses against the renderer's truth, as the issue states its figures:
//   both tips within 10 px       |L - L*| <= 10 and |R - R*| <= 10, px
//   strict PCP at alpha          a jaw (C -> T) is correct when both its ends lie within alpha |C* T*| of
//                                the truth (Ferrari et al. 2008); the share of correct jaws, both jaws counted
//   jaw opening error            |opening - opening*|, degrees
//   re-acquisition               frames from the first frame after a withdrawal in which every part is back
//                                in view to the first frame with both tips within 10 px (and, less strict,
//                                to the first frame found with the joint within half a jaw of the truth),
//                                counting only frames with every part in view (one that slips partly out
//                                again is neither scored nor re-acquirable while out)
// over the frames whose parts are all in view; frames with the instrument withdrawn count as correct when
// the tracker reports it lost. Speed is thread CPU time per track() call.
// Thread-safety: plain values and free functions; RunForcepsSequence uses the tracker it is given.
#pragma once
#include <vector>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_tracker.h"
#include "vision/timing/thread_cpu_clock.h"

namespace st::vision {

struct ForcepsFrameScore {
  bool scored = false;        // all parts in view and not withdrawn
  bool found = false;
  double left_error_px = 1e9, right_error_px = 1e9, joint_error_px = 1e9;
  bool both_tips_within = false;
  int pcp_correct = 0;        // 0..2 jaws
  double opening_error_deg = 1e9, shaft_angle_error_deg = 1e9;
  double jaw_px = 0;          // mean true jaw length in the image
};

ForcepsFrameScore ScoreForcepsFrame(const ForcepsPose& pose, const ForcepsTruth& truth, double tip_tolerance_px = 10.0, double pcp_alpha = 0.5);

struct ForcepsSequenceFigures {
  int frames = 0, scored = 0, found = 0, both_tips_within = 0, pcp_correct = 0;
  int withdrawn_frames = 0, withdrawn_reported_lost = 0;
  std::vector<double> opening_error_deg, shaft_angle_error_deg, tip_error_px, ms_per_frame;
  std::vector<int> reacquisition_frames;  // one per withdrawal that returned; -1 when never re-acquired
  std::vector<int> reacquisition_joint_frames;
  void Add(const ForcepsSequenceFigures& other);
};

// Tracks every frame of `sequence` rendered by `renderer` (the tracker is reset first). frame_callback, if
// set, sees each frame, its pose and score (for drawing).
template <typename Callback>
ForcepsSequenceFigures RunForcepsSequence(const LaparoscopeRenderer& renderer, const std::vector<ForcepsSequenceFrame>& sequence,
                                          ForcepsTracker& tracker, Callback&& frame_callback);
ForcepsSequenceFigures RunForcepsSequence(const LaparoscopeRenderer& renderer, const std::vector<ForcepsSequenceFrame>& sequence,
                                          ForcepsTracker& tracker);

}  // namespace st::vision

#include "vision/forceps/forceps_evaluation_impl.h"
