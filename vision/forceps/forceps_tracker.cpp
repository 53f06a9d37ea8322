#include "vision/forceps/forceps_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/instrument_channel.h"
#include "vision/forceps/jaw_mirror.h"
#include "vision/forceps/jaw_overlap.h"

namespace st::vision {
namespace {

// Whether the image beyond a tip, on the line from the joint through it, is tissue (R - G above the colour
// gate's limit) at most of three points 4-12 px out: a true jaw tip ends the grey instrument there, a
// point in the middle of closed jaws has jaw beyond it. The 3D jaw model cannot tell the two apart (a
// jaw foreshortened to the point's distance fits as well), the image can. False when out of the image.
bool EndsInTissue(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& tip, double max_red_minus_green) {
  const Eigen::Vector2d u = (tip - joint).normalized();
  int tissue = 0;
  for (double out : {4.0, 8.0, 12.0}) {
    const Eigen::Vector2d p = tip + out * u;
    const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
    if (x < 1 || y < 1 || x + 1 >= bgr.cols || y + 1 >= bgr.rows) return false;
    int sum = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Vec3b c = bgr.at<cv::Vec3b>(y + dy, x + dx);
        sum += static_cast<int>(c[2]) - static_cast<int>(c[1]);
      }
    if (sum > 9.0 * max_red_minus_green) ++tissue;
  }
  return tissue >= 2;
}

// Whether a jaw from joint ends at p: tissue beyond p, and no tissue beyond the point a quarter of the way
// back (a point in tissue between open jaws has tissue there too).
bool JawEndsAt(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& p, double max_red_minus_green) {
  return EndsInTissue(bgr, joint, p, max_red_minus_green) && !EndsInTissue(bgr, joint, joint + 0.75 * (p - joint), max_red_minus_green);
}

// Whether a hypothesis lies within radius_px of p: a proposal there would duplicate it.
bool AnyWithin(const std::vector<PartCandidate>& hypotheses, const Eigen::Vector2d& p, double radius_px) {
  return std::any_of(hypotheses.begin(), hypotheses.end(), [&](const PartCandidate& u) { return (u.px - p).norm() < radius_px; });
}

// log((1 - w) exp(-z^2 / 2) + w): a Gaussian's log-likelihood with an outlier share w, in (ln w, 0].
double RobustGaussianLog(double z, double w) { return std::log((1.0 - w) * std::exp(-0.5 * z * z) + w); }

// The forest's best probability of part c on the grid points within one grid step of px, and where;
// nullopt outside the field.
std::optional<PartCandidate> PartAt(const HogField& field, const PartForest& forest, const Eigen::Vector2d& px, PartClass c) {
  const int i0 = static_cast<int>(std::lround(px.x() / HogField::kGrid)), j0 = static_cast<int>(std::lround(px.y() / HogField::kGrid));
  std::optional<PartCandidate> best;
  for (int j = j0 - 1; j <= j0 + 1; ++j)
    for (int i = i0 - 1; i <= i0 + 1; ++i) {
      if (i < field.i0() || i >= field.i1() || j < field.j0() || j >= field.j1()) continue;
      const double p = forest.Probabilities(field, i, j)[static_cast<size_t>(c)];
      if (!best || p > best->probability) best = PartCandidate{Eigen::Vector2d(HogField::kGrid * i, HogField::kGrid * j), p};
    }
  return best;
}

}  // namespace

void SetForcepsInstrument(ForcepsTrackerOptions& options, const ForcepsInstrumentGeometry& g) {
  if (auto e = g.Check(); !e.empty()) throw std::invalid_argument("forceps instrument: " + e);
  options.instrument = g;
  options.opening.jaw_length_mm = g.jaw_length_mm;
  options.opening.shaft.shaft_radius_mm = g.shaft_radius_mm;
  options.opening.shaft.clevis_jaws = g.clevis_length_mm / g.jaw_length_mm;
  options.opening.max_opening_rad = g.max_opening_rad;
  options.max_mirror_opening_rad = g.max_opening_rad;
  options.tip_refinement.half_width_per_length = g.MeanJawRadiusMm() / g.jaw_length_mm;
  options.tip_refinement.tip_radius_per_length = g.jaw_radius_at_tip_mm / g.jaw_length_mm;
  options.overlap.half_width_per_length = g.MeanJawRadiusMm() / g.jaw_length_mm;
}

std::string ForcepsTrackerOptions::Check() const {
  if (auto e = camera.Check(); !e.empty()) return "camera: " + e;
  if (auto e = instrument.Check(); !e.empty()) return "instrument: " + e;
  if (auto e = candidates.Check(); !e.empty()) return "candidates: " + e;
  if (auto e = colour_gate.Check(); !e.empty()) return "colour gate: " + e;
  if (auto e = connectivity.Check(); !e.empty()) return "connectivity: " + e;
  if (auto e = crf.Check(); !e.empty()) return "crf: " + e;
  if (auto e = opening.Check(); !e.empty()) return "opening: " + e;
  if (auto e = tip_refinement.Check(); !e.empty()) return "tip refinement: " + e;
  if (auto e = shaft_end.Check(); !e.empty()) return "shaft end: " + e;
  if (!(shaft_end_sigma_mm > 0 && shaft_end_outlier > 0 && shaft_end_outlier < 1)) return "need shaft_end_sigma_mm > 0 and shaft_end_outlier in (0, 1)";
  if (!(shaft_end_first_station_jaws > 0)) return "shaft_end_first_station_jaws must be positive";
  if (!(max_axis_turn_rad > 0 && max_axis_turn_rad <= 3.1416)) return "max_axis_turn_rad must be in (0, pi]";
  if (full_frame_max_tips < 2 || !(full_frame_from_share > 0 && full_frame_from_share <= 1))
    return "full_frame_max_tips must be at least 2 and full_frame_from_share in (0, 1]";
  if (auto e = overlap.Check(); !e.empty()) return "overlap: " + e;
  if (!(silhouette_outlier > 0 && silhouette_outlier <= 1)) return "silhouette_outlier must be in (0, 1]";
  if (!(max_opening_fit_rms_px > 0)) return "max_opening_fit_rms_px must be positive";
  if (!(min_open_fit_rad >= 0)) return "min_open_fit_rad must not be negative";
  if (!(model_sigma_px > 0)) return "model_sigma_px must be positive";
  if (!(crf_margin >= 0) || max_reranked < 0) return "crf_margin and max_reranked must not be negative";
  if (!(opening_temporal_sigma_rad > 0 && opening_temporal_outlier > 0 && opening_temporal_outlier <= 1))
    return "opening_temporal_sigma_rad must be positive and opening_temporal_outlier in (0, 1]";
  if (!(max_mirror_opening_rad > 0 && max_mirror_opening_rad < 3.14)) return "max_mirror_opening_rad must be in (0, pi)";
  if (!(hidden_tip_probability >= 0 && hidden_tip_probability <= 1)) return "hidden_tip_probability must be in [0, 1]";
  if (!(roi_jaw_lengths > 1 && min_roi_px > 50)) return "roi_jaw_lengths must exceed 1 and min_roi_px 50";
  if (!(hint_shaft_probability >= 0 && hint_shaft_probability <= 1)) return "hint_shaft_probability must be in [0, 1]";
  for (double k : hint_shaft_jaw_lengths)
    if (!(k > 0 && k < 10)) return "hint_shaft_jaw_lengths must be in (0, 10)";
  if (!(min_rotation >= 0 && min_rotation < 1 && min_confidence >= 0 && min_confidence < 1)) return "min_rotation and min_confidence must be in [0, 1)";
  return "";
}

ForcepsTracker::ForcepsTracker(std::shared_ptr<const ForcepsModel> model, ForcepsTrackerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  if (!model_ || !model_->forest) throw std::invalid_argument("forceps tracker: no trained model");
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("forceps tracker: " + e);
}

PartPoints ForcepsTracker::Refine(const cv::Mat& image, const PartPoints& parts) const {
  return image.channels() == 3 ? RefineTips(image, parts, options_.tip_refinement) : parts;
}

// Without the shaft's edges the 3D model fits nearly any two tips (the axis' elevation is free), so it only
// lifts the 2D length prior's penalty for a pair it fits with a clear opening, and only tips that end in
// tissue are paired with the closed reading's tip (a point in the middle of closed jaws would fit as
// well). A closed previous reading says nothing about where the two tips of opening jaws are, so the tips'
// temporal terms are left out of the comparison then.
std::optional<ForcepsTracker::Reading> ForcepsTracker::OpenAlternative(const ForcepsConfiguration& closed, const PartCandidates& candidates,
                                                                       const EdgeMap& edges, double roi_side, const cv::Mat& image,
                                                                       const std::optional<PartPoints>& previous) const {
  ForcepsCrfOptions open_options = options_.crf;
  open_options.require_open = true;
  const bool previous_closed = previous && (previous->left - previous->right).norm() < options_.crf.min_part_distance_px;
  double best_score = closed.log_posterior - (previous_closed ? closed.temporal_tips : 0.0);
  std::optional<Reading> best;
  const auto is_closed_tip = [&](const PartCandidate& u) { return (u.px - closed.parts.left).norm() < 1e-9; };
  for (const auto& t : candidates.tips) {
    if (is_closed_tip(t) || !EndsInTissue(image, closed.parts.joint, t.px, options_.colour_gate.max_red_minus_green)) continue;
    PartCandidates pair = candidates;
    pair.tips.clear();
    for (const auto& u : candidates.tips)
      if (is_closed_tip(u) || &u == &t) pair.tips.push_back(u);
    const auto open = InferForcepsPose(pair, edges, model_->priors, roi_side, previous, open_options);
    if (!open) continue;
    const double score = open->log_posterior - std::log(open->relative_length) - (previous_closed ? open->temporal_tips : 0.0);
    if (score <= best_score) continue;
    const PartPoints parts = Refine(image, open->parts);
    const auto fit = FitForcepsOpening(image, options_.camera, parts, options_.opening);
    if (!fit || fit->rms_px > options_.max_opening_fit_rms_px || fit->opening_rad < options_.min_open_fit_rad) continue;
    best = Reading{*open, parts}, best_score = score;
  }
  return best;
}

// The CRF's joint may lie where the shaft's silhouette ends, the clevis read as the jaws (the toy's joint
// looks like that), rather than at the pivot a clevis ahead: the stations, moved back by the clevis, then
// start a clevis too far behind, and beyond the image for a shaft that leaves it soon (Maryland sequences
// of eval forceps --seed 1: 85 of 570 scored frames without an axis). So the axis is measured again from
// that joint read as the shaft's end, its stations from shaft_end_first_station_jaws (45 -> 34 frames).
// An axis that turned beyond max_axis_turn_rad from the last frame's is not used, and then not retried: the
// retry's stations lie on the clevis when the joint is right, and its axis, once accepted, would hold the
// next frames to itself (random sequence 3 of eval forceps --seed 3: 17 frames 30-40 degrees off).
// Without an axis from this frame's parts, or with one turned too far, the last credible frame's parts place
// the stations (ForcepsTrackerOptions::axis_from_last_parts); their axis is held to the same turn.
std::optional<ShaftAxis> ForcepsTracker::MeasureAxis(const cv::Mat& image, const PartPoints& parts, const ForcepsPose* last) const {
  const auto measure = [&](const PartPoints& p) {
    auto axis = MeasureShaftAxis(image, options_.camera, p, options_.opening.shaft);
    if (axis || options_.opening.shaft.clevis_jaws <= 0) return axis;
    ShaftAxisOptions from_shaft_end = options_.opening.shaft;
    from_shaft_end.clevis_jaws = 0;
    from_shaft_end.first_station_jaws = options_.shaft_end_first_station_jaws;
    return MeasureShaftAxis(image, options_.camera, p, from_shaft_end);
  };
  const auto turned = [&](const std::optional<ShaftAxis>& a) {
    return a && last && last->axis_from_edges && a->axis_in_camera.dot(last->axis_in_camera) < std::cos(options_.max_axis_turn_rad);
  };
  auto axis = measure(parts);
  if ((!axis || turned(axis)) && options_.axis_from_last_parts && last && last->axis_from_edges && last->confidence >= options_.min_confidence)
    axis = measure(last->parts);
  return turned(axis) ? std::nullopt : axis;
}

// With the shaft's edges the axis is fixed and the model's likelihood of the parts separates readings the
// CRF cannot: each pair of tip hypotheses (one for closed jaws) gets its best joint and shaft point from
// the CRF; those within crf_margin of the best CRF score are refined, fitted, and scored with the model's
// term added. The tips the model predicts from the CRF's reading (each tip's mirror) join the hypotheses
// where the forest sees a tip but none lies near. The 2D length prior stays (a second tip on the axis'
// image line fits both ways, see forceps_opening_test.cpp); the end-in-tissue test goes, a short tip lying
// over the other jaw being legitimate. nullopt when the axis is not measured: the caller falls back.
std::optional<ForcepsTracker::Reading> ForcepsTracker::Rerank(const ForcepsConfiguration& crf_best, const PartPoints& crf_parts,
                                                              const PartCandidates& candidates, const std::vector<PartCandidate>& extra_tips,
                                                              const HogField& field, const EdgeMap& edges,
                                                              double roi_side, const cv::Mat& image, const ForcepsPose* last) const {
  const auto axis = MeasureAxis(image, crf_parts, last);
  if (!axis) return std::nullopt;
  const auto crf_fit = FitJawModelOnAxis(options_.camera, *axis, crf_parts, options_.opening);
  if (!crf_fit) return std::nullopt;
  const auto previous = last ? std::optional<PartPoints>(last->parts) : std::nullopt;
  const bool previous_closed = previous && (previous->left - previous->right).norm() < options_.crf.min_part_distance_px;
  const auto crf_score = [&](const ForcepsConfiguration& c) { return c.log_posterior - (previous_closed ? c.temporal_tips : 0.0); };
  // The silhouette's jaw end over a reading's longer jaw (jaw_overlap.h), once per joint and tip.
  std::vector<std::pair<PartPoints, std::optional<Eigen::Vector2d>>> overlap_ends;
  const auto overlap_end = [&](const Eigen::Vector2d& joint, const Eigen::Vector2d& tip) {
    for (const auto& [key, end] : overlap_ends)
      if ((key.joint - joint).norm() < 1e-9 && (key.left - tip).norm() < 1e-9) return end;
    const auto end = FindTipOverJaw(image, joint, tip, options_.overlap);
    overlap_ends.push_back({PartPoints{tip, tip, joint, joint}, end});
    return end;
  };
  // The point a clevis length ahead of an image point, on the axis (nullopt without a clevis).
  const bool clevis = options_.instrument.clevis_length_mm > 0;
  const auto clevis_ahead = [&](const Eigen::Vector2d& px) -> std::optional<Eigen::Vector3d> {
    if (!clevis) return std::nullopt;
    const Eigen::Vector3d ahead = AxisPointNearestRay(*axis, options_.camera.ray(px)) - options_.instrument.clevis_length_mm * axis->axis_in_camera;
    if (ahead.z() < 1) return std::nullopt;
    return ahead;
  };
  // The pivot a clevis length ahead of where the shaft's silhouette ends, once per frame.
  std::optional<Eigen::Vector3d> pivot_from_end;
  if (clevis && options_.use_shaft_end)
    if (const auto end_px = FindShaftEndPx(image, axis->edges, crf_parts, static_cast<int>(options_.opening.shaft.max_half_width_px),
                                           options_.opening.shaft.min_step, options_.shaft_end))
      pivot_from_end = clevis_ahead(*end_px);
  const auto model_term = [&](const JawModelFit& f, const PartPoints& p) {
    double term = -3.0 * (f.rms_px * f.rms_px) / (options_.model_sigma_px * options_.model_sigma_px);
    if (pivot_from_end)
      term += RobustGaussianLog((f.joint_in_camera - *pivot_from_end).dot(axis->axis_in_camera) / options_.shaft_end_sigma_mm, options_.shaft_end_outlier);
    if (last) {
      const double z = (f.opening_rad - last->opening_rad) / options_.opening_temporal_sigma_rad;
      term += RobustGaussianLog(z, options_.opening_temporal_outlier);
    }
    if (options_.silhouette_outlier < 1) {
      // A reading whose shorter tip lies over its longer jaw (or closed) says where the silhouette's jaw end is.
      const bool left_long = (p.left - p.joint).norm() >= (p.right - p.joint).norm();
      const Eigen::Vector2d &long_tip = left_long ? p.left : p.right, &short_tip = left_long ? p.right : p.left;
      if ((long_tip - short_tip).norm() < 1e-9 || TipOverOtherJaw(p.joint, short_tip, long_tip, options_.overlap.half_width_per_length))
        if (const auto end = overlap_end(p.joint, long_tip))
          term += RobustGaussianLog((short_tip - *end).norm() / options_.model_sigma_px, options_.silhouette_outlier);
    }
    return term;
  };
  std::vector<PartCandidate> joints = candidates.joints;
  if (pivot_from_end) {
    const Eigen::Vector2d p = options_.camera.project(*pivot_from_end);
    const bool known = AnyWithin(joints, p, options_.candidates.nms_radius_px);
    const auto there = known ? std::nullopt : PartAt(field, *model_->forest, p, PartClass::kJoint);
    // At least chance (a unary of 0): the geometry, not the forest, placed it.
    if (there) joints.push_back(PartCandidate{p, std::max(there->probability, 1.0 / kPartClasses)});
  }
  if (options_.propose_clevis_joints)
    for (const auto& c : candidates.joints) {
      const auto ahead = clevis_ahead(c.px);
      if (!ahead) continue;
      const Eigen::Vector2d p = options_.camera.project(*ahead);
      const bool known = AnyWithin(joints, p, options_.candidates.nms_radius_px);
      if (known) continue;
      const auto there = PartAt(field, *model_->forest, p, PartClass::kJoint);
      joints.push_back(PartCandidate{p, std::max(c.probability, there ? there->probability : 0.0)});
    }
  std::vector<PartCandidate> tips = candidates.tips;
  tips.insert(tips.end(), extra_tips.begin(), extra_tips.end());
  if (options_.propose_mirror_tips) {
    const auto propose = [&](const Eigen::Vector3d& joint, const Eigen::Vector2d& joint_px, const Eigen::Vector2d& from) {
      for (const auto& p : MirrorTipPx(options_.camera, joint, axis->axis_in_camera, options_.opening.jaw_length_mm, from, options_.max_mirror_opening_rad)) {
        if ((p - from).norm() < options_.crf.min_part_distance_px) continue;
        const bool known = AnyWithin(tips, p, options_.candidates.nms_radius_px);
        auto tip = known ? std::nullopt : PartAt(field, *model_->forest, p, PartClass::kTip);
        if (!tip) continue;
        // A predicted tip over the other jaw shows no end of its own; one where a jaw ends in tissue does,
        // though a slim tapered tip's few grey pixels may leave the forest's vote low.
        if (TipOverOtherJaw(joint_px, p, from, options_.tip_refinement.half_width_per_length) ||
            (options_.mirror_tip_ending_in_tissue && JawEndsAt(image, joint_px, p, options_.colour_gate.max_red_minus_green)))
          tip = PartCandidate{p, std::max(tip->probability, options_.hidden_tip_probability)};
        if (tip->probability >= options_.candidates.min_probability) tips.push_back(*tip);
      }
    };
    // The joint on the axis both from the CRF reading's fit and from the joint's image point: a closed
    // reading of open jaws moves the fit's joint along the axis until the long tip fits closed jaws, and the
    // mirror from there falls back onto the long tip; the joint's image point (the end of the shaft,
    // localised to a pixel or two) does not move.
    const Eigen::Vector3d joints[2] = {crf_fit->joint_in_camera, AxisPointNearestRay(*axis, options_.camera.ray(crf_parts.joint))};
    const Eigen::Vector2d from[2] = {crf_parts.left, crf_parts.right};
    for (int k = 0; k < (crf_best.closed ? 1 : 2); ++k)
      for (const Eigen::Vector3d& joint : joints) propose(joint, crf_parts.joint, from[k]);
    // A CRF joint where the shaft's silhouette ends has its tips at the pivot (the clevis read as closed
    // jaws), whose mirrors say nothing: the tips are mirrored about the pivot a clevis length ahead, from
    // every tip hypothesis (the forest misses a slim tapered tip more often than a broad one).
    if (const auto pivot = clevis_ahead(crf_parts.joint)) {
      const Eigen::Vector2d pivot_px = options_.camera.project(*pivot);
      for (const auto& t : candidates.tips) propose(*pivot, pivot_px, t.px);
    }
  }
  // Closed jaws' tip a jaw length ahead of every joint hypothesis on the axis, when detecting afresh: where
  // the forest sees the joint but none of a slim closed jaw's tips (a whole-frame detection after a loss,
  // its tip budget spent on the tissue's highlights, reads the shaft as the jaws), with the rule of the
  // mirrored tips above. While tracking, the last reading's tips are near.
  if (options_.propose_closed_tips && !last)
    for (const auto& c : joints) {
      const Eigen::Vector3d ahead = AxisPointNearestRay(*axis, options_.camera.ray(c.px)) - options_.opening.jaw_length_mm * axis->axis_in_camera;
      if (ahead.z() < 1) continue;
      const Eigen::Vector2d p = options_.camera.project(ahead);
      if (AnyWithin(tips, p, options_.candidates.nms_radius_px)) continue;
      auto tip = PartAt(field, *model_->forest, p, PartClass::kTip);
      if (!tip) continue;
      if (JawEndsAt(image, c.px, p, options_.colour_gate.max_red_minus_green))
        tip = PartCandidate{p, std::max(tip->probability, options_.hidden_tip_probability)};
      if (tip->probability >= options_.candidates.min_probability) tips.push_back(*tip);
    }
  if (options_.propose_overlap_tips) {
    const Eigen::Vector2d from[2] = {crf_parts.left, crf_parts.right};
    for (int k = 0; k < (crf_best.closed ? 1 : 2); ++k) {
      const auto p = overlap_end(crf_parts.joint, from[k]);
      if (!p) continue;
      const bool known = AnyWithin(tips, *p, options_.candidates.nms_radius_px);
      if (!known) tips.push_back(PartCandidate{*p, options_.hidden_tip_probability});
    }
  }
  struct Scored {
    ForcepsConfiguration configuration;
    double crf = 0;
  };
  std::vector<Scored> readings;
  // Each (joint, tip) pair's connectivity once, for the many subsets scored below.
  std::vector<double> conn(joints.size() * tips.size()), pair_conn;
  for (size_t c = 0; c < joints.size(); ++c)
    for (size_t t = 0; t < tips.size(); ++t) conn[c * tips.size() + t] = edges.Connectivity(joints[c].px, tips[t].px);
  PartCandidates pair = candidates;
  for (size_t a = 0; a < tips.size(); ++a)
    for (size_t b = a; b < tips.size(); ++b) {
      pair.tips = a == b ? std::vector<PartCandidate>{tips[a]} : std::vector<PartCandidate>{tips[a], tips[b]};
      ForcepsCrfOptions o = options_.crf;
      o.require_open = a != b;
      for (size_t c = 0; c < joints.size(); ++c) {
        pair.joints = {joints[c]};
        pair_conn = a == b ? std::vector<double>{conn[c * tips.size() + a]} : std::vector<double>{conn[c * tips.size() + a], conn[c * tips.size() + b]};
        if (auto r = InferForcepsPose(pair, pair_conn, model_->priors, roi_side, previous, o)) readings.push_back({*r, crf_score(*r)});
      }
    }
  std::sort(readings.begin(), readings.end(), [](const Scored& x, const Scored& y) { return x.crf > y.crf; });
  const double top = std::max(crf_score(crf_best), readings.empty() ? -1e300 : readings.front().crf);
  Reading best{crf_best, crf_parts, crf_fit->rms_px, axis->axis_in_camera};
  double best_score = crf_score(crf_best) + model_term(*crf_fit, crf_parts);
  int fitted = 0;
  for (const auto& r : readings) {
    if (r.crf < top - options_.crf_margin || fitted >= options_.max_reranked) break;
    if ((r.configuration.parts.left - crf_best.parts.left).norm() < 1e-9 && (r.configuration.parts.right - crf_best.parts.right).norm() < 1e-9 &&
        (r.configuration.parts.joint - crf_best.parts.joint).norm() < 1e-9)
      continue;
    if (r.crf <= best_score) break;  // the model's terms are never positive
    ++fitted;
    const PartPoints parts = Refine(image, r.configuration.parts);
    const auto fit = FitJawModelOnAxis(options_.camera, *axis, parts, options_.opening);
    if (!fit) continue;
    const double score = r.crf + model_term(*fit, parts);
    if (score > best_score) best = Reading{r.configuration, parts, fit->rms_px, axis->axis_in_camera}, best_score = score;
  }
  return best;
}

ForcepsPose ForcepsTracker::Detect(const cv::Mat& image, const cv::Mat& grey, const FrameExclusions& exclusions, const cv::Rect& roi, const ForcepsPose* last,
                                   const ForcepsSearchHint* hint) const {
  const auto previous = last ? std::optional<PartPoints>(last->parts) : std::nullopt;
  ForcepsPose pose;
  pose.roi = roi;
  const HogField field(grey, roi);
  const cv::Mat gate = image.channels() == 3 ? InstrumentColourGate(image, field, options_.colour_gate, exclusions) : cv::Mat();
  PartCandidatesOptions candidate_options = options_.candidates;
  if (roi.area() > options_.full_frame_from_share * image.cols * image.rows)
    candidate_options.max_tips = std::max(candidate_options.max_tips, options_.full_frame_max_tips);
  PartCandidates candidates = FindPartCandidates(field, *model_->forest, gate, candidate_options);
  // The tips beyond the tracking budget (the weakest) are for the 3D jaw model's judgement only: judged by
  // the 2D priors alone, more clutter makes forceps shapes of tissue.
  std::vector<PartCandidate> extra_tips;
  if (static_cast<int>(candidates.tips.size()) > options_.candidates.max_tips) {
    extra_tips.assign(candidates.tips.begin() + options_.candidates.max_tips, candidates.tips.end());
    candidates.tips.resize(static_cast<size_t>(options_.candidates.max_tips));
  }
  if (hint) {
    // The hint's shaft: points on its axis behind the head, at least at chance (the hint saw the shaft).
    const double jaw = hint->jaw_px > 0 ? hint->jaw_px : 0.25 * options_.min_roi_px;
    for (double k : options_.hint_shaft_jaw_lengths) {
      const Eigen::Vector2d p = hint->head_px + k * jaw * hint->towards_handle;
      const bool known = AnyWithin(candidates.shafts, p, options_.candidates.nms_radius_px);
      if (known) continue;
      const auto shaft = PartAt(field, *model_->forest, p, PartClass::kShaft);
      if (shaft) candidates.shafts.push_back(PartCandidate{p, std::max(shaft->probability, options_.hint_shaft_probability)});
    }
  }
  pose.patches = candidates.patches_evaluated;
  for (const auto& t : candidates.tips) pose.tip_hypotheses.push_back(t.px);
  for (const auto& c : candidates.joints) pose.joint_hypotheses.push_back(c.px);
  // Edges for the connectivity: the region plus the reach of a jaw beyond it.
  const int pad = 40;
  const EdgeMap edges(grey, cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad), options_.connectivity);
  const double roi_side = std::max(roi.width, roi.height);
  auto best = InferForcepsPose(candidates, edges, model_->priors, roi_side, previous, options_.crf);
  if (!best) return pose;
  pose.parts = Refine(image, best->parts);
  bool model_fits = false;
  if (image.channels() == 3) {
    if (auto r = Rerank(*best, pose.parts, candidates, extra_tips, field, edges, roi_side, image, last)) {
      best = r->configuration, pose.parts = r->parts;
      pose.axis_from_edges = true;
      pose.axis_in_camera = r->axis_in_camera;
      model_fits = options_.model_fit_accepts && r->fit_rms_px <= options_.max_opening_fit_rms_px;
    } else if (best->closed) {
      if (auto open = OpenAlternative(*best, candidates, edges, roi_side, image, previous)) best = open->configuration, pose.parts = open->parts;
    }
  }
  const Eigen::Vector2d d = best->parts.shaft - best->parts.joint;
  pose.shaft_angle_rad = std::atan2(d.y(), d.x());
  const Eigen::Vector2d theta = PartAngles(best->parts);
  pose.image_opening_rad = std::abs(theta[1] - theta[0]);
  pose.opening_rad = pose.image_opening_rad;
  pose.confidence = best->shape * best->consistency * (best->unary[0] + best->unary[1] + best->unary[2]) / 3.0;
  const bool shape_ok = model_fits || (best->shape >= options_.min_rotation && pose.confidence >= options_.min_confidence);
  pose.status = shape_ok && best->consistency >= 1.0 ? ForcepsStatus::kOk : ForcepsStatus::kLost;
  return pose;
}

ForcepsPose ForcepsTracker::track(const cv::Mat& image, const std::optional<ForcepsSearchHint>& hint) {
  if (hint && !(hint->head_px.allFinite() && hint->towards_handle.allFinite() && std::abs(hint->towards_handle.norm() - 1) < 1e-3 &&
                std::isfinite(hint->jaw_px) && hint->jaw_px >= 0))
    throw std::invalid_argument("forceps tracker: the search hint needs a finite head, a unit shaft direction and a jaw length >= 0");
  if (image.empty() || image.cols != options_.camera.width || image.rows != options_.camera.height)
    throw std::invalid_argument("forceps tracker: the image must be " + std::to_string(options_.camera.width) + "x" +
                                std::to_string(options_.camera.height));
  if (image.type() != CV_8UC3 && image.type() != CV_8U) throw std::invalid_argument("forceps tracker: the image must be 8-bit BGR or grey");
  const cv::Mat grey = InstrumentChannel(image, model_->channel);
  const FrameExclusions exclusions = image.channels() == 3 ? FindFrameExclusions(image, options_.colour_gate) : FrameExclusions{};
  const cv::Rect full(0, 0, grey.cols, grey.rows);
  ForcepsPose pose;
  bool done = false;
  if (last_) {
    const PartPoints& p = last_->parts;
    const double jaw = std::max((p.left - p.joint).norm(), (p.right - p.joint).norm());
    const double side = std::max(options_.min_roi_px, options_.roi_jaw_lengths * jaw);
    const cv::Rect roi = cv::Rect(static_cast<int>(p.joint.x() - 0.5 * side), static_cast<int>(p.joint.y() - 0.5 * side),
                                  static_cast<int>(side), static_cast<int>(side)) & full;
    if (!roi.empty()) {
      pose = Detect(image, grey, exclusions, roi, &*last_);
      done = pose.status == ForcepsStatus::kOk;
    }
  }
  if (!done && hint) {
    const double side = std::max(options_.min_roi_px, options_.roi_jaw_lengths * hint->jaw_px);
    const cv::Rect roi = cv::Rect(static_cast<int>(hint->head_px.x() - 0.5 * side), static_cast<int>(hint->head_px.y() - 0.5 * side),
                                  static_cast<int>(side), static_cast<int>(side)) & full;
    if (!roi.empty()) {
      pose = Detect(image, grey, exclusions, roi, nullptr, &*hint);
      done = pose.status == ForcepsStatus::kOk;
    }
  }
  if (!done) {
    pose = Detect(image, grey, exclusions, full, nullptr);
    pose.full_frame = true;
  }
  if (pose.status == ForcepsStatus::kOk) {
    const auto previous_opening = last_ ? std::optional<double>(last_->opening_rad) : std::nullopt;
    const auto fit = FitForcepsOpening(image, options_.camera, pose.parts, options_.opening, previous_opening);
    if (fit && fit->rms_px <= options_.max_opening_fit_rms_px) pose.opening_rad = fit->opening_rad;
    last_ = pose;
  } else {
    last_.reset();
  }
  return pose;
}

}  // namespace st::vision
