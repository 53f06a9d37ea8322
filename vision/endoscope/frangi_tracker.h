// Monocular markerless instrument tracker after Agustinos and Voros (CARE 2015): rough low-chroma regions
// (shaft_regions.h), shaft borders and tip from a low-scale Frangi filter (shaft_lines.h), the 3D axis and
// tip from the borders' tangent planes and the known shaft radius (shaft_pose_3d.h), and frame-to-frame
// tracking by the candidate most compatible with each instrument's previous pose, dropping a track after
// several misses so that it is found again from scratch.
//
// Image reduction follows the paper's ratios relative to its 720-pixel-wide video: regions on an image
// about region_width_px wide, the Frangi filter on one about frangi_width_px wide (integer factors).
//
// Thread-safety: a FrangiTracker holds the previous frame's tracks and the image buffers it reuses from
// frame to frame (also in detect()); use one per stream, from one thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "vision/camera/camera_model.h"
#include "vision/endoscope/border_refine.h"
#include "vision/endoscope/frangi.h"
#include "vision/endoscope/head_search.h"
#include "vision/endoscope/hough_shafts.h"
#include "vision/endoscope/instrument_track.h"
#include "vision/endoscope/shaft_lines.h"
#include "vision/endoscope/shaft_regions.h"

namespace st::vision {

struct FrangiTrackerOptions {
  FrangiTrackerOptions() { lines.tip_rule = TipRule::kHeadCentre; }
  ShaftRegionOptions regions;
  // The rough fit's tip is the head's centre: the border refinement runs from it (the tube, not the
  // jaws) and the head search refines the head and the tip from its ends.
  ShaftLineOptions lines;
  FrangiOptions frangi;  // sigma 2, beta 0.5, c = 0.5 max S: the paper's values
  // Working widths, pixels: the paper halves its 720 px video for regions and quarters it for Frangi.
  double region_width_px = 360.0;
  double frangi_width_px = 180.0;
  // Also propose boxes from long parallel edge pairs (hough_shafts.h), for shafts whose low-chroma
  // region merges with a dark shadow so that no box of the chroma mask is shaft-like. Off by default: on
  // the real sequence it found no shaft the regions missed (text overlays and speculars make the pairs)
  // and it costs a Hough transform per frame.
  bool line_pair_boxes = false;
  HoughShaftOptions line_pairs;
  int max_line_pair_boxes = 6;
  // Search each tracked instrument's previous pose as a box too (the paper refines inside the box most
  // compatible with the previous pose; this also covers frames where no region box is shaft-like).
  bool predicted_boxes = true;
  // Sub-pixel borders on the full image (border_refine.h); needed for 3D, where depth follows width.
  bool refine_borders = true;
  BorderRefineOptions refine;
  // After the refinement, the tube's end, the jaw tips and the head's centre along the refined axis at
  // full resolution (head_search.h); tip_px becomes its tip and head_px its head. Off: the rough fit's
  // tip by lines.tip_rule, and no head_px.
  bool search_head = true;
  HeadSearchOptions head;
  // Most instruments reported per frame (a laparoscopic scene rarely shows more than three).
  int max_instruments = 3;
  // Hysteresis: a candidate continuing a track (compatible with its previous pose) needs only this share
  // of lines.min_confidence; a new track needs all of it. An instrument whose contrast drops for a while
  // (its shaft against tissue of the same low chroma) is followed through, while clutter of that
  // confidence does not start tracks. 1 turns the hysteresis off.
  double continue_confidence_fraction = 0.75;
  // Frames a track may go unmatched before it is dropped and the instrument searched from scratch.
  int max_misses = 5;
  // Largest change of a matched instrument between frames: axis angle (degrees) and tip displacement as
  // a fraction of the image diagonal. Instruments move slowly at 25-30 Hz; larger jumps are another tool.
  double max_turn_deg = 20.0;
  double max_jump_fraction = 0.25;
  // Two candidate shafts closer than this in angle (degrees) and axis distance (fraction of the image
  // width) are one instrument found twice; the better supported one is kept.
  double duplicate_angle_deg = 8.0;
  double duplicate_distance_fraction = 0.04;
  // 3D: the camera of the images (same size) and the instrument shaft radius, mm. Without a camera the
  // tracker is 2D only.
  std::optional<PinholeCamera> camera;
  double shaft_radius_mm = 2.5;  // 5 mm instruments, the most common laparoscopic size
  std::string Check() const;
};

class FrangiTracker final : public EndoscopeTracker {
 public:
  explicit FrangiTracker(FrangiTrackerOptions options);  // throws std::invalid_argument
  TrackedFrame track(const cv::Mat& bgr, const cv::Mat& unused_right = cv::Mat()) override;
  void reset() override;

  // The shaft candidates of one frame without tracking (every box that yields a border pair with at least
  // continue_confidence_fraction x lines.min_confidence).
  // predicted: boxes (full-image pixels) where tracked instruments were, searched as well, so that a
  // shaft whose region merges with a shadow in this frame is still refined where it was.
  std::vector<ShaftFit> detect(const cv::Mat& bgr, const std::vector<cv::RotatedRect>& predicted = {}) const;

 private:
  struct Track {
    int id;
    InstrumentTrack last;
    int misses;
  };
  FrangiTrackerOptions options_;
  // Reused images (see ShaftRegionWorkspace): buffers only, no state between frames.
  mutable ShaftRegionWorkspace workspace_;
  mutable cv::Mat small_, chroma_frangi_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

}  // namespace st::vision
