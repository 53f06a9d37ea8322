// Stereo tip tracker after Dockter, Sweet and Kowalewski (IROS 2014): the shaft line pairs of
// hough_shafts.h found in each channel independently, the tip at the pair's endpoints nearest the prior
// (the last tip of the track, the image centre at initialisation), left and right pairs matched by shaft
// angle, (for a rectified or near-rectified rig) tip row and width, depth from the tips by calibrated
// triangulation or by a fitted empirical model (stereo_depth.h). The 3D axis is the intersection of the
// planes spanned by each channel's axis line and its camera centre.
// Our changes to the paper, in order:
//  - pairs grey between their borders and chromatic beyond both (stereo_pair_check.h) are tried first,
//    before a border paired with the highlight stripe along a lit shaft; a pair on a shaft already taken
//    is not a second instrument;
//  - both channels' borders and shaft ends to sub-pixel (border_refine.h);
//  - the tip at the end of the head beyond the shaft, the jaws (stereo_head_end.h), in the left channel;
//  - its depth by matching the head along the epipolar line, with the disparity's change along the
//    shaft (stereo_tip_disparity.h); the right tip is the 3D tip's projection.
// When the head or its match fails, the shaft's end is the tip and each channel's tip ray is cut with the
// other channel's axis plane, so the 3D tip is one point of the 3D axis and both reported tips are its
// projections.
//
// Thread-safety: a StereoTipTracker keeps the previous frame's tracks; one per stream, one thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "vision/endoscope/border_refine.h"
#include "vision/endoscope/hough_shafts.h"
#include "vision/endoscope/instrument_track.h"
#include "vision/endoscope/stereo_depth.h"
#include "vision/endoscope/stereo_head_end.h"
#include "vision/endoscope/stereo_pair_check.h"
#include "vision/endoscope/stereo_tip_disparity.h"

namespace st::vision {

struct StereoTipTrackerOptions {
  HoughShaftOptions pairs;
  // Width of the image the Hough front end runs on, pixels (integer reduction of the input): the pairs
  // only need to be found there, the sub-pixel refinement on the full image restores the precision.
  double hough_width_px = 320.0;
  // Left-right match: largest shaft angle difference (degrees) and tip row difference (fraction of the
  // image height, after undistortion; a calibrated endoscope is within a few pixels of rectified).
  double max_angle_diff_deg = 8.0;
  double max_row_diff_fraction = 0.03;
  // Largest ratio of the two channels' shaft widths (pixels): both see the shaft at nearly one depth,
  // so 1.5 leaves room for a shaft pointing along the baseline at close range and for Hough jitter.
  double max_width_ratio = 1.5;
  int max_instruments = 2;  // the paper tracks the two tools of a da Vinci scene
  int max_misses = 5;
  // Sub-pixel borders and tip in both channels before depth: a 5 mm baseline gives ~23 px of disparity
  // at 100 mm, so a 1 px tip error is 4 mm of depth; the paper's raw Hough endpoints are not enough.
  bool refine = true;
  BorderRefineOptions refine_options{3.0, 4.0, 48, 0.4, true};
  // Triangulation puts the tip on the 3D axis: each channel's tip ray is cut with the other channel's axis
  // plane unless that plane is within this angle (degrees) of the ray's epipolar plane, where the cut is
  // ill-conditioned (a shaft along the epipolar lines) and the midpoint of the tip rays is taken instead.
  // 10 degrees: the cut's depth error grows as 1 / sin of the angle, ~6x the image tip error there.
  double min_epipolar_deg = 10.0;
  // Pairs grey between their borders and chromatic beyond both (stereo_pair_check.h) are tried first in
  // the left-right match: a border paired with the highlight stripe along the shaft comes after them.
  bool check_pairs = true;
  ShaftPairCheckOptions pair_check;
  // The tip at the end of the head (the jaws beyond the black shaft, stereo_head_end.h) in the left
  // channel, and its depth by matching the head along the epipolar line (stereo_tip_disparity.h); when
  // either fails, the shaft's end and the axis-plane cut above.
  bool match_head = true;
  HeadEndOptions head;
  TipDisparityOptions disparity;
  // Depth from an empirical model instead of triangulation, when given.
  std::optional<DepthModel> depth_model;
  std::string Check() const;
};

class StereoTipTracker final : public EndoscopeTracker {
 public:
  StereoTipTracker(StereoCamera stereo, StereoTipTrackerOptions options);  // throws std::invalid_argument
  // left_bgr and right_bgr: the two channels at the stereo camera's sizes.
  TrackedFrame track(const cv::Mat& left_bgr, const cv::Mat& right_bgr) override;
  void reset() override;

 private:
  struct Track {
    int id;
    Eigen::Vector2d left_tip, right_tip;
    int misses;
  };
  StereoCamera stereo_;
  StereoTipTrackerOptions options_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

}  // namespace st::vision
