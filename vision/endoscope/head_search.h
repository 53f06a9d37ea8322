// The instrument's head along a refined shaft axis: where the full-width tube ends (E, the clevis) and
// where the tool ends (T, the jaw tips), for the monocular tracker after border refinement.
//
// The rough fit (shaft_lines.h) reads both on the low-chroma mask of the reduced region image; there
// steel jaws a few pixels thick blur into the tissue, and its run is bounded by the region's box. Here,
// on the full-resolution image, from back_off_ratio silhouette widths before the rough E towards the
// tip, each station u classes the pixels across the axis (+-0.75 silhouette widths) as tool (CIELab
// chroma under the region's Otsu threshold), tissue, or clipped (all channels near saturation). A
// clipped run touching a tool pixel across is the tool's own highlight (metal shines along its length)
// and becomes tool; one surrounded by tissue is a wet highlight of the tissue and stays apart, so a
// highlight beside the jaws does not carry the tip onto the tissue. E is where the tool's width stays
// under head_width_ratio of the tube's low-chroma width over half a width; T the distal end of the run
// of tool pixels on the axis or core_ratio tube widths off it (open prongs), crossing gaps of at most
// max_gap_ratio tube widths, at most max_head_ratio tube widths beyond E.
//
// The walk stops within max_gap of the rough T: beyond it the rough run saw tissue, and tissue paler
// than the threshold continues many real tools. The exception is a rough run that its box cut off
// (ShaftFit::run_bounded_by_box) where the tube is still at full width: a box holding only the handle
// part of the shaft; there the walk goes on.
//
// The reported tip is T moved back by tip_inset_ratio silhouette widths (never behind E): jaws end in
// rounded caps, and the point where the jaws close (the tip of 3D tracking) is the centre of the caps,
// not their outline. The head's centre is (E + T) / 2.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct HeadSearchOptions {
  // Width, as a share of the tube's, under which the tool is past its tube (jaws, hook, clevis).
  double head_width_ratio = 0.75;
  // The jaws are sought on the axis and this many tube widths either side of it: open prongs of 5 mm
  // graspers (opening up to ~0.3 rad over 15-20 mm) sit ~0.3 widths off the axis.
  double core_ratio = 0.3;
  // Gap along the axis, in tube widths, that the head's run may cross (the dark joints of a clevis, a
  // highlight of the tissue over the jaws) before it counts as ended.
  double max_gap_ratio = 0.5;
  // Longest head beyond the tube, in tube widths (as ShaftLineOptions::max_head_ratio).
  double max_head_ratio = 4.0;
  // A pixel whose three channels are all at least this level (0..255) is a highlight or its blurred
  // fringe: white, which no tissue is (its red channel leads by far) and which steel reaches only where
  // it shines. 200, not the sensor's clipping level: the low-chroma fringe of a wet highlight on tissue
  // otherwise counts as tool and carries the tip over a highlight touching the jaws.
  double clipped_level = 200.0;
  // The walk starts this many tube widths before the rough fit's end of the tube, towards the handle, so
  // that a rough end found too far (over a highlight) is walked again from the tube.
  double back_off_ratio = 1.5;
  // Tip inset from the outline of the jaws, in tube widths: the radius of the jaws' rounded end. 0.2:
  // a jaw is about 0.4-0.5 shaft diameters thick.
  double tip_inset_ratio = 0.2;
  std::string Check() const;
};

struct HeadEnds {
  Eigen::Vector2d shaft_end_px = Eigen::Vector2d::Zero();  // E, the end of the full-width tube
  Eigen::Vector2d distal_px = Eigen::Vector2d::Zero();     // T, the outline of the jaw tips
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();        // T moved back by the tip inset
  Eigen::Vector2d head_px = Eigen::Vector2d::Zero();       // (E + T) / 2, the head's centre
};

// bgr: the full-resolution frame; max_chroma: the tool / tissue threshold in chroma units. axis: refined,
// dir towards the handle; rough_end_px, rough_distal_px: the rough fit's E and T; rough_run_bounded: the
// rough run ended at its box; tube_width_px: the tube's low-chroma width; silhouette_width_px: between
// the refined borders. field_of_view in full-image pixels. nullopt when the walk has no start inside the
// view. Throws std::invalid_argument for a wrong image type or bad options.
std::optional<HeadEnds> SearchHead(const cv::Mat& bgr, double max_chroma, const ImageLine& axis,
                                   const Eigen::Vector2d& rough_end_px, const Eigen::Vector2d& rough_distal_px, bool rough_run_bounded,
                                   double tube_width_px, double silhouette_width_px,
                                   const cv::Rect& field_of_view, const HeadSearchOptions& options);

}  // namespace st::vision
