// Fine extraction of a shaft inside one rough region (Agustinos and Voros, CARE 2015, section 2.2): the
// region's oriented box is widened and split in two halves along its long axis; in each half a Hough
// transform over the Frangi response finds one shaft border; the pair must be nearly parallel; the axis is
// their bisector.
//
// Tip, two rules. kFrangiMax (the paper): the strongest Frangi response along the axis from the box
// centre to beyond its end. kHeadCentre (ours, for annotations that mark the instrument head, i.e. the
// jaws or hook between the end of the shaft tube and the distal tip): along the axis, the shaft end E is
// where the low-chroma width first falls under head_width_ratio of the shaft's width between its
// borders, the distal end T is where the low-chroma run along the axis stops; the head is (E + T) / 2,
// which is T itself for a tool without a narrower head. kDistalEnd: T, the instrument's distal tip
// (jaw tips), what 3D tracking wants.
//
// Weighted Hough: each pixel of the half with Frangi response V > min_response votes V for the lines
// through it whose direction is within max_tilt of the box's, parametrised by (tilt phi, offset o) with
// o = v cos(phi) - u sin(phi) in the box frame (u along the box, v across). The winning line is refined
// by weighted total least squares over the pixels within refine_band of it.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/instrument_track.h"

namespace st::vision {

enum class TipRule { kFrangiMax, kHeadCentre, kDistalEnd };

struct ShaftLineOptions {
  TipRule tip_rule = TipRule::kDistalEnd;
  // Width, as a share of the shaft's, under which the tool is past its tube (jaws, hook, clevis).
  double head_width_ratio = 0.75;
  // Gap along the axis, as a share of the tube width, that a low-chroma run may have (speculars, the
  // dark joints of a clevis) before it counts as ended.
  double max_gap_ratio = 0.5;
  // Longest instrument head (from the end of the full-width tube to the distal tip) in tube widths.
  // 5 mm graspers, dissectors, scissors and clip appliers have 15-20 mm jaws, 3-4 diameters; the image
  // only foreshortens them. Bounds the run when tissue or a specular touching the jaws is grey too.
  double max_head_ratio = 4.0;
  // Largest angle between a border and the box axis, degrees. 12: a rough box follows the shaft to a few
  // degrees; perspective makes the borders of a close shaft converge by a few more.
  double max_tilt_deg = 12.0;
  // Hough angle step, degrees. 0.5 keeps the axis well under the 3 degree goal before refinement.
  double tilt_step_deg = 0.5;
  // Largest angle between the two borders, degrees (parallel-line constraint, with perspective: the
  // silhouette lines of a shaft pointing 45 degrees into the view from 40 mm converge by over 10 degrees).
  double max_border_angle_deg = 15.0;
  // Frangi responses below this do not vote ("a very low threshold" in the paper).
  double min_response = 0.05;
  // Widening of the box across, as a factor of its half-width, so both borders lie inside.
  double widen_factor = 1.6;
  // Half-width of the band around a Hough line whose pixels refine it, in Frangi-image pixels.
  double refine_band_px = 1.5;
  // Smallest share of a border's length with Frangi support for the border to count. 0.2: a dark shaft
  // against tissue of nearly its own low chroma (a teal clip applier on purple tissue) keeps Frangi
  // support on only a quarter of its borders; clutter is rejected by the confidence (support x region
  // contrast) rather than by support alone. 0.3 lost that applier in 12 frames of the real sequence.
  double min_border_support = 0.2;
  // Confidence = mean border support x region contrast (the low-chroma fill between the borders less
  // the emptier of the two bands outside them); fits under this are rejected as text, speculars or folds.
  double min_confidence = 0.2;
  std::string Check() const;
};

struct ShaftFit {
  InstrumentTrack track;       // axis, borders, tip, confidence (no id, no 3D)
  double width_px = 0;         // distance between the borders at the box centre
  double tube_width_px = 0;    // the tube's low-chroma width (median over the handle half of the box)
  // The distal run stopped at the bound of the box or the view, not at the tool's end: a box holding
  // only the handle part of a shaft, so E and T are only lower bounds.
  bool run_bounded_by_box = false;
  Eigen::Vector2d frangi_tip_px = Eigen::Vector2d::Zero();  // the paper's tip
  Eigen::Vector2d distal_px = Eigen::Vector2d::Zero();      // T, the end of the low-chroma run
  Eigen::Vector2d shaft_end_px = Eigen::Vector2d::Zero();   // E, the end of the full-width tube
};

// frangi: the Frangi response of a reduced image, full_per_frangi_px pixels of the full image per pixel
// of it; tool_mask: the low-chroma mask (CV_8U) of an image full_per_mask_px smaller than the full one.
// box: the rough region in full-image pixels; field_of_view in full-image pixels (the box end nearer its
// border is the handle side). Returns nothing when no border pair passes the constraints.
std::optional<ShaftFit> FitShaftInBox(const cv::Mat& frangi, double full_per_frangi_px, const cv::Mat& tool_mask,
                                      double full_per_mask_px, const cv::RotatedRect& box,
                                      const cv::Rect& field_of_view, const ShaftLineOptions& options);

}  // namespace st::vision
