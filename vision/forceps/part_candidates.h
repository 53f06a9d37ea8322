// Part hypotheses from the part forest: the forest's class probabilities on every patch centre of a region
// (5 px grid), then per class the strongest local maxima (greedy non-maximum suppression), each refined to
// sub-grid precision by the probability-weighted centroid of its 3x3 grid neighbourhood. These are the
// discrete state spaces Lambda_i of the CRF's variables.
// An optional colour gate restricts the hypotheses to greyish pixels: steel jaws and black shafts have
// R ~ G, while tissue, blood, vessels and fat are red or yellow (R - G of 45 and more at the renderer's and
// a real laparoscope's white balance); the wet highlights are white and pass, and the forest tells them
// apart. It is the laparoscopic counterpart of the paper's reduced search space, and skips most patches.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/forceps/burnt_in_text.h"
#include "vision/forceps/hog_field.h"
#include "vision/forceps/part_forest.h"

namespace st::vision {

struct PartCandidatesOptions {
  // Hypotheses kept per class. Two tips per instrument plus clutter (the smaller suppression radius below
  // leaves more of it); one joint; many shaft points.
  int max_tips = 14, max_joints = 6, max_shafts = 6;
  // Lowest forest probability worth a hypothesis: a chance-level vote over four classes is 0.25.
  float min_probability = 0.2f;
  // Suppression radius, px: above the 5 px grid step, so that one tip gives one hypothesis, and below the
  // 6-12 px between the tips of nearly closed jaws when one of them is foreshortened (its tip then lies
  // part-way along the other jaw), which a radius of half a jaw (12 px) merged into a closed reading.
  double nms_radius_px = 7.0;
  // Patches whose mean gradient magnitude (levels/px) is below this are skipped: flat tissue carries no
  // part, and skipping it halves the forest's work.
  float min_energy = 3.0f;
  std::string Check() const;
};

// The dead border of real video: captured laparoscope frames often carry a band of video black along their
// sides (the grabber's blanking, a letterbox), whose step to the lit image the forest reads as an
// instrument's edge. A side's band is the run of whole image lines (columns for the left and right sides,
// rows for top and bottom) of which at least line_share of the pixels have every channel at or below
// max_level; rendered frames, lit to their edges, have none.
struct DeadBorderOptions {
  bool enabled = true;
  // Video black (BT.601 level 16) plus an analogue capture's pedestal and noise: black bands of real
  // captures read 16-40; lit tissue and an instrument's lit middle stay above it. 8-bit levels.
  int max_level = 48;
  // A line of the band is dark almost throughout; a black shaft or a shadow darkens a part of a line only.
  double line_share = 0.9;
  // At most this share of the image's width (height) per side: beyond it the frame is dark, not framed.
  double max_side_share = 0.25;
  std::string Check() const;
};

// The rectangle of live content in an 8-bit BGR image (the whole image when it has no dead border).
cv::Rect VideoContentRect(const cv::Mat& bgr, const DeadBorderOptions& options = {});

struct ColourGateOptions {
  // A patch centre is evaluated when some pixel of the 5x5 px around it has R - G (8-bit levels) at most
  // this; <= 0 disables the gate. Half-way between a steel or black instrument (0-10) and fat, the palest
  // tissue (45). Any pixel, not the mean: the tip of a tapered jaw covers a few pixels of its patch
  // centre's 5x5 (the mean of which is the tissue's), and real steel mirrors the tissue's red (R - G 15-40
  // on the real sequence's jaws, 10-25 where they are darkest).
  double max_red_minus_green = 28.0;
  // Patch centres whose 50x50 px patch overlaps the image's dead border (VideoContentRect) are not
  // evaluated: their HOG holds the border's step, which no rendered training patch had (the HOG field
  // replicates the image beyond its edges instead). Applies also when the colour test is disabled.
  DeadBorderOptions dead_border;
  // Patch centres inside a line of burnt-in text (burnt_in_text.h) are not evaluated: letters make tips.
  // Applies also when the colour test is disabled.
  BurntInTextOptions burnt_in_text;
  std::string Check() const;
};

// What the gate leaves out of a whole frame whatever the region: the live content (VideoContentRect) and the
// lines of burnt-in text (FindBurntInText, empty when disabled). Found once per frame, they serve every
// region searched in it: a frame whose tracking region fails is searched again around a hint and on the
// whole frame, and the text search costs ~3 ms at 640x480 each time.
struct FrameExclusions {
  cv::Rect content;
  std::vector<cv::Rect> text_lines;
};
// Throws std::invalid_argument when the options fail Check() or the image is not 8-bit BGR.
FrameExclusions FindFrameExclusions(const cv::Mat& bgr, const ColourGateOptions& options = {});

// The gate on the patch-centre grid of `field` (rows j, columns i, CV_8U, 255 = evaluate), from the 8-bit
// BGR image the field's grey came from; exclusions: FindFrameExclusions of that image (found here without
// them). Throws std::invalid_argument for a non-BGR image.
cv::Mat InstrumentColourGate(const cv::Mat& bgr, const HogField& field, const ColourGateOptions& options = {});
cv::Mat InstrumentColourGate(const cv::Mat& bgr, const HogField& field, const ColourGateOptions& options, const FrameExclusions& exclusions);

struct PartCandidate {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  double probability = 0.0;
};

struct PartCandidates {
  std::vector<PartCandidate> tips, joints, shafts;
  int patches_evaluated = 0;
};

// gate: empty, or InstrumentColourGate of the same field. Throws std::invalid_argument when the options fail
// Check() or the gate does not match the field.
PartCandidates FindPartCandidates(const HogField& field, const PartForest& forest, const cv::Mat& gate,
                                  const PartCandidatesOptions& options = {});

}  // namespace st::vision
