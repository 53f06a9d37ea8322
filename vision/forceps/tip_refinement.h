// Refines the CRF's jaw tips to the jaws' ends. The part forest localises a tip to about a patch cell and
// sometimes fires part-way along a long jaw; the jaw itself is a grey (steel) run on red tissue, so the
// end is found by walking from the joint through the tip hypothesis, along the line joint -> tip and keeping
// to the jaw's centre across it, to where R - G (or the chroma, chroma_walk) rises above the level between
// jaw and tissue (options.adaptive_level), and backing off by the jaw's radius at the tip (the renderer's and
// the truth's tip is the centre of the jaw's rounded end). The move is accepted only when it stays within
// max_shift of the hypothesis, in jaw lengths.
// A tip that lies over the other jaw in the image is left where it is: with the jaws' plane near edge-on
// (or one jaw foreshortened towards the camera) the shorter jaw ends over the longer one, and the grey run
// beyond it is the other jaw, which the walk would follow to the other jaw's end and so turn an open reading
// into a closed one. "Over" is within the jaws' image width (two half-widths of the longer jaw, the less
// foreshortened one) of the longer jaw's centre line, short of its end.
// Thread-safety: a free function; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "vision/forceps/forceps_priors.h"

namespace st::vision {

struct TipRefinementOptions {
  // R - G above which a pixel is tissue, 8-bit levels (the colour gate's limit).
  double max_red_minus_green = 28.0;
  // Jaw half-width as a share of the jaw's image length, at least 1.5 px: the mean over the jaw, for whether
  // a tip lies over the other jaw (the toy grasper: 0.45 x 2.5 mm over 12 mm = 0.094), and at the tip, by
  // which the tip (the centre of the jaw's rounded end) lies short of the jaw's end on the tissue (the same
  // for the toy's untapered jaws, a third of it for a dissector's). SetForcepsInstrument
  // (forceps_tracker.h) sets both from the instrument's geometry.
  double half_width_per_length = 0.094;
  double tip_radius_per_length = 0.094;
  // Largest accepted move, jaw lengths.
  double max_shift = 0.6;
  // How far the walk may move across per px along, to keep to the jaw's centre, and how far from the line
  // joint -> tip in all, px (0: a straight walk). A tip placed half a grid cell (2.5 px) beside its jaw turns
  // the line by 3-7 degrees on a 20-50 px jaw, and the line leaves a tapered tip's last 1-2 px wide pixels
  // before their end. Measured with eval forceps --seed 1..3 --appearance maryland, both tips within 10 px:
  // straight 0.898 / 0.887 / 0.883; 0.25 px and 4 px 0.914 / 0.914 / 0.920; 0.5 px and 5 px 0.926 / 0.904 /
  // 0.902; 0.5 px and 8 px (seeds 2, 3) 0.902 / 0.898: a wider drift wanders more often than it helps.
  double ridge_step_px = 0.25;
  double ridge_max_px = 4.0;
  // Whether the walk compares the centre line's pixel with a level half-way between this jaw's R - G and
  // the tissue's beside it, rather than a 3 px mean with max_red_minus_green: steel mirroring red tissue
  // reads R - G 20-40 (a dissector's jaws on the real sequence, its renders), near the fixed limit, and a
  // tapered tip's last pixels are narrower than 3 px, so the fixed walk stopped 10-15 px short of a
  // Maryland dissector's tips (the commonest miss of `eval forceps --appearance maryland`). Measured with
  // eval forceps --seed 1, both tips within 10 px: Maryland 0.779 -> 0.851, random instruments 0.833 ->
  // 0.882, the toy 0.951 -> 0.958; opening error median 2.2 -> 1.4 deg on the Maryland sequences.
  bool adaptive_level = true;
  // Whether that level is of the chroma (max - min of B, G, R) rather than of R - G: steel is grey whatever
  // the tissue's hue, while R - G reads yellow tissue (fat, a yellow-tinted render) and its highlights as
  // steel, and the walk ran on over them past the tip. Measured with eval forceps --seed 1..5, both tips
  // within 10 px, R - G -> chroma: Maryland 0.914 / 0.914 / 0.920 / 0.890 / 0.883 -> 0.930 / 0.922 / 0.918
  // / 0.906 / 0.876; random (seeds 1-3) 0.937 / 0.914 / 0.920 -> 0.946 / 0.914 / 0.904. Off until understood:
  // on the toy grasper's sequence of track_forceps_command_test.cpp it moved the grasp's end by 10 frames
  // (grasp time 1.43 s against the truth's 1.1 s; 1.03 s with R - G).
  bool chroma_walk = false;
  // The jaw's level is the median over this stretch of the jaw, in jaw lengths from the joint: its inner
  // part, on the jaw even when the hypothesis lies short of the tip or a little beyond it.
  double jaw_level_from = 0.25, jaw_level_to = 0.6;
  // The tissue's level is sampled this far beyond two jaw half-widths to either side of the centre line, px
  // (clear of the jaw's blurred edge).
  double tissue_gap_px = 4.0;
  // Below this contrast between tissue and jaw, 8-bit levels, the fixed limit is used (the median levels
  // carry noise of a few levels).
  double min_contrast = 12.0;
  std::string Check() const;
};

// parts with both tips moved to their jaws' ends (but a tip over the other jaw, see above); unchanged on a
// grey image.
PartPoints RefineTips(const cv::Mat& bgr, const PartPoints& parts, const TipRefinementOptions& options = {});

// Whether `tip` lies over the jaw joint -> other_tip in the image: nearer the joint than other_tip, and within
// two half-widths of that jaw (half_width_per_length of its image length, at least 1.5 px) of its centre line.
bool TipOverOtherJaw(const Eigen::Vector2d& joint, const Eigen::Vector2d& tip, const Eigen::Vector2d& other_tip, double half_width_per_length);

}  // namespace st::vision
