// Forceps pose per frame: tips, joint, shaft orientation, jaw opening and a confidence, by detection in a
// region of interest around the last joint (part forest -> hypotheses -> exact CRF inference), with
// automatic recovery: when a part has no hypothesis in the region, or the chosen configuration's rotation
// likelihood or consistency is low, the region is widened to the whole frame and the frame is detected
// again; without a credible configuration there either, the instrument is reported lost and the next frame
// starts from the whole frame. No manual re-initialisation.
// Thread-safety: a ForcepsTracker holds the last pose; not thread-safe, use one per video stream. The
// model it shares is immutable.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/forceps/bezier_connectivity.h"
#include "vision/forceps/forceps_crf.h"
#include "vision/forceps/forceps_model.h"
#include "vision/forceps/forceps_opening.h"
#include "vision/forceps/part_candidates.h"
#include "vision/forceps/tip_refinement.h"

namespace st::vision {

struct ForcepsTrackerOptions {
  PinholeCamera camera;
  PartCandidatesOptions candidates;
  ColourGateOptions colour_gate;  // used on colour frames
  ConnectivityOptions connectivity;
  ForcepsCrfOptions crf;
  ForcepsOpeningOptions opening;
  TipRefinementOptions tip_refinement;  // used on colour frames
  // Largest rms residual, px, of the 3D jaw model fit for its opening to be trusted over the image angle.
  double max_opening_fit_rms_px = 3.0;
  // Side of the region of interest, in longest-jaw lengths (px) of the last pose: the shaft point lies
  // 1.5 jaw lengths behind the joint and the instrument moves between frames. Never below min_roi_px.
  double roi_jaw_lengths = 5.0;
  double min_roi_px = 200.0;
  // Below this rotation likelihood (0..1) the configuration is not a forceps shape and the frame is
  // detected again on the whole image; a found pose whose confidence stays below min_confidence is lost.
  double min_rotation = 0.02;
  double min_confidence = 0.01;
  std::string Check() const;
};

enum class ForcepsStatus { kOk, kLost };

struct ForcepsPose {
  ForcepsStatus status = ForcepsStatus::kLost;
  PartPoints parts;
  double shaft_angle_rad = 0.0;       // image direction joint -> shaft point, atan2(dy, dx)
  double opening_rad = 0.0;           // 3D jaw opening from the model fit (image angle when the fit fails)
  double image_opening_rad = 0.0;     // angle between the jaws in the image
  double confidence = 0.0;            // rotation likelihood x consistency x mean tip/joint probability, 0..1
  bool full_frame = false;            // this frame was (re-)detected on the whole image
  cv::Rect roi;                       // the region of the final detection
  int patches = 0;                    // forest evaluations this frame
  std::vector<Eigen::Vector2d> tip_hypotheses;  // the region's tip hypotheses (for drawing and diagnosis)
};

class ForcepsTracker {
 public:
  // Throws std::invalid_argument when the options fail Check() or the model has no forest.
  ForcepsTracker(std::shared_ptr<const ForcepsModel> model, ForcepsTrackerOptions options);
  // bgr: the camera's 8-bit BGR image (or grey) at the camera's size.
  ForcepsPose track(const cv::Mat& image);
  void reset() { last_.reset(); }

 private:
  ForcepsPose Detect(const cv::Mat& image, const cv::Mat& grey, const cv::Rect& roi, const std::optional<PartPoints>& previous) const;
  std::shared_ptr<const ForcepsModel> model_;
  ForcepsTrackerOptions options_;
  std::optional<ForcepsPose> last_;
};

}  // namespace st::vision
