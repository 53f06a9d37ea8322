// The stereo tissue pipeline run end to end on rendered scenes with ground truth (tissue_scenes.h),
// shared by the tissue tests and `smart-trocar eval prior-seg`:
//   1. rectification check on a bare-tissue frame; the right images are shifted by the measured row offset;
//   2. the constant disparity offset fitted from calibration frames of the bare tissue at known depths
//      (the laparoscope advanced and withdrawn along its axis);
//   3. per contact point: the instrument segmented with its kinematic prior (stage 1), the tissue depth in
//      the tip sphere of a hovering frame against the truth, and the indentation between that frame and
//      (a) the grasper pressing press_mm into the tissue, (b) another exposure of the hovering scene (no
//      indentation: a detection there is a false one).
//
// Thread-safety: free function; safe from several threads.
#pragma once
#include <functional>
#include <vector>

#include "vision/segmentation/prior_segmenter.h"
#include "vision/tissue/disparity_offset.h"
#include "vision/tissue/indentation.h"
#include "vision/tissue/rectification_check.h"
#include "vision/tissue/tip_depth.h"
#include "vision/tissue/tissue_scenes.h"

namespace st::vision {

struct TissueEvaluationOptions {
  TissueSceneOptions scene;
  int calibration_frames = 5;
  double calibration_span_mm = 40.0;  // advances from -span/2 to +span/2: depths 80-120 mm at 100 mm
  int contact_points = 8;
  double press_mm = 2.0;              // the indentation
  RectificationCheckOptions rectification;
  StereoDisparityOptions disparity;   // its offset_px is replaced by the fitted one
  TipSphereOptions sphere;
  IndentationOptions indentation;
  PriorSegmenterOptions segmentation;
  std::string Check() const;
};

struct TissueContactResult {
  double median_error_mm = 0;         // |Z - Z_true| over the hovering frame's tissue pixels in the sphere
  int pixels = 0;
  Indentation pressed, unpressed;     // against the hovering frame
  double ms_per_frame = 0;            // thread CPU time of one frame's depth map (disparity included)
};

struct TissueEvaluation {
  RectificationCheck rectification;
  DisparityOffsetFit offset;
  std::vector<TissueContactResult> contacts;
  double pooled_median_error_mm = 0;  // over all contact frames' pixels
};

// on_contact: called per contact point with the hovering and pressed frames and their depth maps (for
// pictures); may be empty. Throws std::invalid_argument for bad options.
using TissueContactView = std::function<void(int index, const TissueFrame& hover, const TissueFrame& pressed, const TipDepthMap& hover_map,
                                             const TipDepthMap& pressed_map)>;
TissueEvaluation EvaluateTissueDepth(const TissueEvaluationOptions& options, const TissueContactView& on_contact = {});

}  // namespace st::vision
