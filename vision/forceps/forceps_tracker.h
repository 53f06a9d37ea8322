// Forceps pose per frame: tips, joint, shaft orientation, jaw opening and a confidence, by detection in a
// region of interest around the last joint (part forest -> hypotheses -> exact CRF inference), with
// automatic recovery: when a part has no hypothesis in the region, or the chosen configuration's rotation
// likelihood or consistency is low, the region is widened to the whole frame and the frame is detected
// again; without a credible configuration there either, the instrument is reported lost and the next frame
// starts from the whole frame. No manual re-initialisation. Given a search hint (ForcepsSearchHint: another
// tracker's or the trocar's idea of where the instrument is), a lost instrument is searched for around the
// hint's head first, with shaft hypotheses on its axis, and then on the whole frame.
// The CRF's reading is then judged by the 3D jaw model (forceps_opening.h) when the shaft's edges fix its
// axis: every pair of tip hypotheses (one hypothesis for closed jaws) gets its best joint and shaft point
// from the CRF, and the readings near the best CRF score gain the model's likelihood of their parts,
// -1/2 sum (r / sigma)^2 over the joint's and tips' residuals; the best total wins. A closed reading of
// open jaws with one jaw foreshortened, or seen near edge-on (the short tip over the long jaw), leaves the
// closed jaws' tip off the shaft's image line, where no closed forceps at the shaft's depth and tilt puts
// it. The tips the model predicts from the CRF's tips (each jaw's mirror about the axis, jaw_mirror.h, with
// the joint on the axis both where the CRF reading's fit puts it and at the joint's image point) join the
// hypotheses where the forest sees a tip but none lies near (the short jaw's tip after a return), or where
// the predicted tip lies over the other jaw (the shorter jaw of edge-on jaws), which no patch can show;
// so does the end of a jaw the silhouette shows over a reading's longer jaw (jaw_overlap.h), which also
// judges the readings that put their shorter tip over that jaw (or are closed), and the 3D opening's
// continuity from the last frame separates the two readings the geometry of edge-on jaws leaves. For an
// instrument with a clevis, where the shaft's silhouette ends (shaft_end.h) places the pivot a clevis
// length ahead, which both proposes a joint and scores each reading's joint along the axis.
// Without the edges a closed reading is challenged as before: by the open pairs of its tip with each tip
// hypothesis that ends in tissue, one the model fits with a clear opening scored without the 2D length
// prior.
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
#include "vision/forceps/instrument_geometry.h"
#include "vision/forceps/jaw_overlap.h"
#include "vision/forceps/part_candidates.h"
#include "vision/forceps/shaft_end.h"
#include "vision/forceps/tip_refinement.h"

namespace st::vision {

struct ForcepsTrackerOptions {
  PinholeCamera camera;
  // The instrument's geometry (catalogue): set it with SetForcepsInstrument, which derives the stages'
  // geometry (the 3D jaw model's lengths, the jaws' image widths, the shaft's stations) from it too.
  ForcepsInstrumentGeometry instrument;
  PartCandidatesOptions candidates;
  ColourGateOptions colour_gate;  // used on colour frames
  ConnectivityOptions connectivity;
  ForcepsCrfOptions crf;
  ForcepsOpeningOptions opening;
  TipRefinementOptions tip_refinement;  // used on colour frames
  // Largest rms residual, px, of the 3D jaw model fit for its opening to be trusted over the image angle.
  double max_opening_fit_rms_px = 3.0;
  // Smallest 3D opening, rad, for an open configuration fitted by the jaw model to challenge a closed
  // reading: the closed component of the priors ends near 0.25 rad (ForcepsPriorsOptions::closed_below_rad).
  double min_open_fit_rad = 0.25;
  // Spread of the parts' residual under the 3D jaw model, px: the localisation of the part hypotheses
  // after refinement (a few px), by which the model's likelihood enters a reading's score.
  double model_sigma_px = 3.0;
  // Whether the tip the model predicts from a closed reading's tip is proposed where no hypothesis lies
  // within the suppression radius, with the forest's tip probability there (at least the candidates'
  // min_probability), and largest opening for it, rad (the catalogue's grasper opens to ~70 degrees).
  bool propose_mirror_tips = true;
  double max_mirror_opening_rad = 1.2;
  // Tip probability given a predicted tip that lies over the other jaw in the image (tip_refinement.h's
  // TipOverOtherJaw), at least: the shorter jaw of a pair seen near edge-on ends over, or behind, the
  // longer one, where no patch shows a tip's end on tissue, so the forest's low vote there (jaw middles are
  // its hard negatives) is no evidence against it. Chance over the four classes: the CRF's unary is then 0.
  double hidden_tip_probability = 0.25;
  // So is a predicted tip where a jaw ends in tissue (the instrument ends beyond it, not a quarter of the
  // way back towards the joint): a slim tapered jaw's tip covers a few pixels of its patch, and the forest
  // votes low there although the image shows the end.
  bool mirror_tip_ending_in_tissue = true;
  // Whether the tip of a jaw ending over a CRF reading's jaw, where the silhouette shows one
  // (jaw_overlap.h), is proposed too, with hidden_tip_probability.
  bool propose_overlap_tips = true;
  // Whether the tip of closed jaws a jaw length ahead of each joint hypothesis along the measured axis is
  // proposed too, by the rule of the mirrored tips, when detecting afresh (Rerank). With full_frame_max_tips,
  // eval forceps --seed 3 --appearance maryland, both tips within 10 px: 0.863 -> 0.871 (0.891 when also
  // proposed while tracking, but seed 2 and the random instruments lost as much).
  bool propose_closed_tips = true;
  JawOverlapOptions overlap;
  // Where the silhouette shows a jaw ending over a reading's longer jaw, a reading whose shorter tip lies
  // over that jaw (or a closed one) is judged by the distance of its shorter tip from that end too, a robust
  // Gaussian of spread model_sigma_px with this outlier share (a highlight beside the jaws can make a false
  // end; the penalty stays below -ln w, 3 nats). 1 turns the term off.
  double silhouette_outlier = 0.05;
  // Readings (pairs of tip hypotheses) whose CRF score is within crf_margin (nats) of the best are judged
  // by the model too, at most max_reranked of them (each costs a fit). A frame has ~1500 readings (every
  // joint hypothesis with every tip pair, the proposals included) and the true one may rank well below the
  // sixteenth by the CRF alone: eval forceps --appearance maryland, both tips within 10 px / strict PCP,
  // seed 1: 0.851 / 0.915 at 16, 0.868 / 0.932 at 48, 0.875 / 0.932 at 128 (0.872 with 12 nats at 64);
  // seed 2: 0.809 / 0.869 at 16, 0.826 / 0.878 at 48 and 128; the toy's seed 1 0.958 -> 0.960 at 64.
  double crf_margin = 8.0;
  int max_reranked = 64;
  // The 3D opening's continuity between frames in the model's judgement, a robust Gaussian on the change
  // from the last frame's opening: log((1 - w) exp(-d^2 / (2 sigma^2)) + w). Jaws seen near edge-on leave
  // two readings the geometry cannot tell apart (the long tip's viewing ray meets the sphere of the jaw's
  // length twice: the jaw tilted towards or away from the camera, and closed jaws always have such an open
  // twin), which differ in opening by tens of degrees; a grasper opens or closes fully (~70 degrees) in a
  // third of a second at the fastest, 7-8 degrees per frame at 30 Hz. The outlier share w bounds the
  // penalty (-ln w, 3 nats) so that a misread frame does not lock the next ones.
  double opening_temporal_sigma_rad = 0.14;
  double opening_temporal_outlier = 0.05;
  // Side of the region of interest, in longest-jaw lengths (px) of the last pose: the shaft point lies
  // 1.5 jaw lengths behind the joint and the instrument moves between frames. Never below min_roi_px.
  double roi_jaw_lengths = 5.0;
  double min_roi_px = 200.0;
  // Tip hypotheses kept when a region covers more than full_frame_from_share of the image (the whole-frame
  // detection after a loss): the candidates' max_tips is the budget of a tracking region, and over the
  // whole frame the wet highlights of the tissue fill it before a slim jaw's weaker tips. The CRF still
  // takes the strongest max_tips; the others join the readings the 3D jaw model judges (with the shaft's
  // edges), as without the model more clutter makes forceps shapes of tissue alone.
  int full_frame_max_tips = 40;
  double full_frame_from_share = 0.5;
  // Below this rotation likelihood (0..1) the configuration is not a forceps shape and the frame is
  // detected again on the whole image; a found pose whose confidence stays below min_confidence is lost.
  // Unless the 3D jaw model on the shaft's measured axis fits the reading within max_opening_fit_rms_px:
  // the 2D rotation prior stands in for the instrument's shape, which the model then checks itself, and
  // the prior's open component (fitted on all rolls and tilts at once) is narrow for open jaws whose plane
  // is tilted, whose image angles to the shaft differ by tens of degrees (a tapered jaw's tip, located a
  // little short, moves them further).
  double min_rotation = 0.02;
  double min_confidence = 0.01;
  bool model_fit_accepts = true;
  // Whether a joint hypothesis is also proposed a clevis length ahead of itself along the shaft's measured
  // axis, with its probability (or the forest's joint probability there, if higher), when the instrument
  // has a clevis: where the shaft's silhouette ends looks like the toy's joint (its shaft ends at the jaws),
  // and the forest fires there; the pivot lies instrument.clevis_length_mm further on, where the forest's
  // joint vote may be weak (the clevis narrows into the jaws without a step). The 3D jaw model judges both.
  bool propose_clevis_joints = true;
  // Whether, for an instrument with a clevis, the readings' joints are judged by where the shaft's
  // silhouette ends (shaft_end.h): the pivot lies instrument.clevis_length_mm ahead of the end along the
  // measured axis, so the model's joint gains a robust Gaussian of its distance from there (sigma in mm along
  // the axis: the end is found to a pixel or two, ~0.3 mm at 60 mm, and a clevis' rounded end blurs it), and
  // a joint hypothesis is proposed at that pivot. A reading that takes the clevis for closed jaws (its joint
  // at the shaft's end, its tips at the pivot) fits the jaw model about as well as the true one when the
  // jaws are foreshortened; it does not fit the end.
  bool use_shaft_end = true;
  double shaft_end_sigma_mm = 1.5;
  double shaft_end_outlier = 0.05;
  ShaftEndOptions shaft_end;
  // When the axis is not measured from a CRF joint (a clevis further back, MeasureAxis) and is measured
  // again from that joint read as the shaft's end, the stations start this many jaw lengths behind it: a
  // shaft ending over a clevis has a flat end, no rounded one to keep clear of.
  double shaft_end_first_station_jaws = 0.25;
  // Largest turn of the shaft's measured 3D axis from the last frame's, rad, for the axis to be used: a
  // hand-held instrument turns a few degrees per frame at 30 Hz, while edges found on a clevis' taper or on
  // tissue beside the shaft give axes tens of degrees off (eval forceps --seed 2 --appearance maryland:
  // 38 axes beyond 10 degrees of the truth, 27 of them in failed frames, all but a few 30-100 degrees off).
  // Such an axis is not used (MeasureAxis): the frame is judged as without the edges. Maryland seed 2, both
  // tips within 10 px: 0.857 -> 0.873.
  double max_axis_turn_rad = 0.25;
  // Whether, when tracking and this frame's CRF reading gives no axis (no edges at its stations: its shaft
  // point on tissue, its joint on a jaw) or one turned beyond max_axis_turn_rad, the stations are placed from
  // the last frame's parts instead (the shaft moves a few px between frames), when the last pose was a
  // credible forceps shape by itself (confidence >= min_confidence, not held by the model fit alone: a wrong
  // last reading would vouch for its own axis). eval forceps, both tips within 10 px / strict PCP: Maryland
  // seed 3 0.871 / 0.971 -> 0.883 / 0.980, random seed 2 0.887 / 0.954 -> 0.902 / 0.963; random seed 3
  // 0.912 -> 0.906, Maryland seeds 1 and 2 0.900 -> 0.898, 0.891 -> 0.887, the toy's unchanged.
  bool axis_from_last_parts = true;
  // With a search hint, shaft hypotheses on its axis this many jaw lengths behind its head (a quarter of
  // min_roi_px stands for the jaw when the hint does not know it), each with the forest's shaft
  // probability there but at least hint_shaft_probability: the hint has seen the shaft, where a real
  // instrument's coating (unlike the rendered ones the forest learnt) may give no shaft vote at all.
  // Chance over the four classes, 0.25, makes the CRF's unary 0.
  std::vector<double> hint_shaft_jaw_lengths = {1.0, 1.5, 2.0};
  double hint_shaft_probability = 0.25;
  std::string Check() const;
};

// options.instrument = geometry, and the stages' geometry from it: the 3D jaw model's jaw length and shaft
// radius, the jaws' mean and tip half-widths per jaw length for the tip refinement and the jaw overlap,
// and the shaft's stations moved back by the clevis. Throws std::invalid_argument when geometry fails Check().
void SetForcepsInstrument(ForcepsTrackerOptions& options, const ForcepsInstrumentGeometry& geometry);

// Where another source expects the instrument when the tracker has lost it: the markerless shaft tracker's
// head and axis (vision/endoscope), or the trocar's kinematic prior (the instrument's tip and shaft from the
// trocar camera, projected into the laparoscope image). Image px.
struct ForcepsSearchHint {
  Eigen::Vector2d head_px = Eigen::Vector2d::Zero();         // the head's centre (clevis and jaws)
  Eigen::Vector2d towards_handle = Eigen::Vector2d::UnitX();  // unit image direction of the shaft from the head
  double jaw_px = 0.0;                                        // expected jaw length in the image; 0 unknown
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
  bool axis_from_edges = false;       // the reading was judged by the 3D jaw model on the shaft's measured axis
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d::Zero();  // that axis, unit, joint -> shaft (zero without it)
  cv::Rect roi;                       // the region of the final detection
  int patches = 0;                    // forest evaluations this frame
  std::vector<Eigen::Vector2d> tip_hypotheses;  // the region's tip hypotheses (for drawing and diagnosis)
  std::vector<Eigen::Vector2d> joint_hypotheses;  // and its joint hypotheses
};

class ForcepsTracker {
 public:
  // Throws std::invalid_argument when the options fail Check() or the model has no forest.
  ForcepsTracker(std::shared_ptr<const ForcepsModel> model, ForcepsTrackerOptions options);
  // bgr: the camera's 8-bit BGR image (or grey) at the camera's size. hint: where to search first when the
  // last pose is lost (before the whole frame), and shaft hypotheses there. Throws std::invalid_argument
  // for a wrong image or a hint without a finite head and a unit direction.
  ForcepsPose track(const cv::Mat& image, const std::optional<ForcepsSearchHint>& hint = std::nullopt);
  void reset() { last_.reset(); }

 private:
  // last: the last frame's pose when tracking (nullptr when detecting afresh). exclusions: the frame's
  // (FindFrameExclusions), found once for all its regions; unused on a grey image.
  ForcepsPose Detect(const cv::Mat& image, const cv::Mat& grey, const FrameExclusions& exclusions, const cv::Rect& roi, const ForcepsPose* last,
                     const ForcepsSearchHint* hint = nullptr) const;
  PartPoints Refine(const cv::Mat& image, const PartPoints& parts) const;
  struct Reading {
    ForcepsConfiguration configuration;
    PartPoints parts;  // refined
    double fit_rms_px = 1e9;  // of the parts under the 3D jaw model on the shaft's measured axis (Rerank)
    Eigen::Vector3d axis_in_camera = Eigen::Vector3d::Zero();  // that axis (Rerank)
  };
  // The shaft's 3D axis from the edges at stations behind the parts' joint (or the last frame's parts),
  // nullopt when none is found or it turned too far (max_axis_turn_rad, axis_from_last_parts).
  // last: the last frame's pose when tracking (nullptr when detecting afresh).
  std::optional<ShaftAxis> MeasureAxis(const cv::Mat& image, const PartPoints& parts, const ForcepsPose* last) const;
  // The reading the CRF and the 3D jaw model together prefer (colour frames with the shaft's edges found).
  // last as above; extra_tips: tip hypotheses judged here only (full_frame_max_tips).
  std::optional<Reading> Rerank(const ForcepsConfiguration& crf_best, const PartPoints& crf_parts, const PartCandidates& candidates,
                                const std::vector<PartCandidate>& extra_tips, const HogField& field, const EdgeMap& edges, double roi_side,
                                const cv::Mat& image, const ForcepsPose* last) const;
  // Without the edges: an open configuration that explains the frame better than a closed reading.
  std::optional<Reading> OpenAlternative(const ForcepsConfiguration& closed, const PartCandidates& candidates, const EdgeMap& edges,
                                         double roi_side, const cv::Mat& image, const std::optional<PartPoints>& previous) const;
  std::shared_ptr<const ForcepsModel> model_;
  ForcepsTrackerOptions options_;
  std::optional<ForcepsPose> last_;
};

}  // namespace st::vision
