#include "vision/endoscope/frangi_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/shaft_pose_3d.h"

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Angle between two shaft directions, radians, modulo pi.
double AxisAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0));
}

// The point a track follows and predicts its box from: the head's centre, steadier than the jaw tips
// (which a highlight or pale tissue may lengthen for a frame) and the point the rough fit also gives.
Eigen::Vector2d TrackPoint(const InstrumentTrack& t) { return t.head_px.value_or(t.tip_px); }

int Factor(double width, double target) { return std::max(1, static_cast<int>(std::lround(width / target))); }

}  // namespace

std::string FrangiTrackerOptions::Check() const {
  if (auto e = regions.Check(); !e.empty()) return "regions: " + e;
  if (auto e = lines.Check(); !e.empty()) return "lines: " + e;
  if (auto e = frangi.Check(); !e.empty()) return "frangi: " + e;
  if (!(region_width_px >= 32)) return "region_width_px must be at least 32";
  if (!(frangi_width_px >= 32 && frangi_width_px <= region_width_px)) return "frangi_width_px must be in [32, region_width_px]";
  if (max_instruments < 1) return "max_instruments must be at least 1";
  if (auto e = refine.Check(); !e.empty()) return "refine: " + e;
  if (auto e = head.Check(); !e.empty()) return "head: " + e;
  if (max_misses < 0) return "max_misses must not be negative";
  if (!(continue_confidence_fraction > 0 && continue_confidence_fraction <= 1)) return "continue_confidence_fraction must be in (0, 1]";
  if (!(max_turn_deg > 0)) return "max_turn_deg must be positive";
  if (!(max_jump_fraction > 0)) return "max_jump_fraction must be positive";
  if (!(shaft_radius_mm > 0)) return "shaft_radius_mm must be positive";
  if (camera) {
    if (auto e = camera->Check(); !e.empty()) return "camera: " + e;
  }
  return "";
}

FrangiTracker::FrangiTracker(FrangiTrackerOptions options) : options_(std::move(options)) {
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("FrangiTrackerOptions: " + e);
}

void FrangiTracker::reset() {
  tracks_.clear();
}

std::vector<ShaftFit> FrangiTracker::detect(const cv::Mat& bgr, const std::vector<cv::RotatedRect>& predicted) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("FrangiTracker needs an 8-bit BGR image");
  if (options_.camera && (bgr.cols != options_.camera->width || bgr.rows != options_.camera->height)) {
    throw std::invalid_argument("frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                " but the camera is " + std::to_string(options_.camera->width) + "x" +
                                std::to_string(options_.camera->height));
  }
  const int rf = Factor(bgr.cols, options_.region_width_px);
  const int ff = std::max(rf, Factor(bgr.cols, options_.frangi_width_px));
  cv::Mat small;
  if (rf > 1) {
    cv::resize(bgr, small_, cv::Size(bgr.cols / rf, bgr.rows / rf), 0, 0, cv::INTER_AREA);
    small = small_;
  } else {
    small = bgr;
  }
  const ShaftRegionResult& regions = ExtractShaftRegions(small, options_.regions, workspace_);
  cv::Mat chroma_f;
  if (ff > rf) {
    cv::resize(regions.chroma, chroma_frangi_, cv::Size(bgr.cols / ff, bgr.rows / ff), 0, 0, cv::INTER_AREA);
    chroma_f = chroma_frangi_;
  } else {
    chroma_f = regions.chroma;
  }
  const Hessian hessian = ComputeHessian(chroma_f, options_.frangi.sigma);
  const cv::Rect fov(regions.field_of_view.x * rf, regions.field_of_view.y * rf, regions.field_of_view.width * rf,
                     regions.field_of_view.height * rf);

  std::vector<cv::RotatedRect> boxes = predicted;
  for (const ShaftRegion& region : regions.regions) {
    cv::RotatedRect box = region.box;
    box.center *= static_cast<float>(rf);
    box.size.width *= static_cast<float>(rf);
    box.size.height *= static_cast<float>(rf);
    boxes.push_back(box);
  }
  if (options_.line_pair_boxes) {
    const auto pairs = DetectShaftPairs(small, options_.line_pairs);
    const double diagonal = std::hypot(small.cols, small.rows);
    int added = 0;
    for (const ShaftPair& p : pairs) {
      if (added >= options_.max_line_pair_boxes) break;
      // Like a region box: the handle end near the border of the view.
      const Eigen::Vector2d handle = 0.5 * (p.handle_end_px[0] + p.handle_end_px[1]);
      const cv::Rect& v = regions.field_of_view;
      const double to_border = std::min({handle.x() - v.x, v.x + v.width - 1 - handle.x(), handle.y() - v.y,
                                         v.y + v.height - 1 - handle.y()});
      if (to_border > options_.regions.max_entry_distance_fraction * diagonal) continue;
      const Eigen::Vector2d centre = 0.25 * (p.tip_end_px[0] + p.tip_end_px[1] + p.handle_end_px[0] + p.handle_end_px[1]);
      const Eigen::Vector2d dir = (p.borders[0].dir + p.borders[1].dir).normalized();
      const double length = 0.5 * p.length_px;
      boxes.emplace_back(cv::Point2f(static_cast<float>(centre.x() * rf), static_cast<float>(centre.y() * rf)),
                         cv::Size2f(static_cast<float>(length * rf), static_cast<float>(p.separation_px * rf)),
                         static_cast<float>(std::atan2(dir.y(), dir.x()) * 180.0 / kPi));
      ++added;
    }
  }

  ShaftLineOptions lines = options_.lines;
  lines.min_confidence *= options_.continue_confidence_fraction;
  std::vector<ShaftFit> fits;
  for (const cv::RotatedRect& box : boxes) {
    // c = 0.5 max S over the widened box, as the paper filters inside each box.
    cv::RotatedRect wide = box;
    wide.size.width *= 1.6f;
    wide.size.height *= 1.6f;
    const cv::Rect r = wide.boundingRect();
    const cv::Rect roi(r.x / ff, r.y / ff, r.width / ff + 1, r.height / ff + 1);
    const cv::Mat response = FrangiResponse(hessian, options_.frangi, roi);
    if (auto fit = FitShaftInBox(response, ff, regions.tool_mask, rf, box, fov, lines)) fits.push_back(*fit);
  }
  // One instrument found in two boxes: keep the better supported.
  std::sort(fits.begin(), fits.end(), [](const ShaftFit& a, const ShaftFit& b) { return a.track.confidence > b.track.confidence; });
  std::vector<ShaftFit> kept;
  for (const ShaftFit& f : fits) {
    bool duplicate = false;
    for (const ShaftFit& k : kept) {
      if (AxisAngle(f.track.axis.dir, k.track.axis.dir) < options_.duplicate_angle_deg * kPi / 180.0 &&
          std::abs(k.track.axis.signed_distance(f.track.axis.point_px)) < options_.duplicate_distance_fraction * bgr.cols) {
        duplicate = true;
      }
    }
    if (!duplicate) kept.push_back(f);
  }
  if (options_.refine_borders) {
    for (ShaftFit& f : kept) RefineBorders(bgr, ff, options_.refine, f.track);
  }
  if (options_.search_head) {
    for (ShaftFit& f : kept) {
      const ImageLine& axis = f.track.axis;
      const Eigen::Vector2d on_axis = axis.point_px + (f.shaft_end_px - axis.point_px).dot(axis.dir) * axis.dir;
      const double width = std::abs(f.track.borders[0].signed_distance(on_axis) - f.track.borders[1].signed_distance(on_axis));
      auto ends = SearchHead(bgr, regions.otsu_chroma, axis, f.shaft_end_px,
                             f.distal_px, f.run_bounded_by_box, f.tube_width_px, width, fov, options_.head);
      if (ends) {
        f.track.tip_px = ends->tip_px;
        f.track.head_px = ends->head_px;
        f.distal_px = ends->distal_px;
        f.shaft_end_px = ends->shaft_end_px;
      } else {
        // No walk (its start outside the view): the rough fit's head and distal end.
        f.track.head_px = f.track.tip_px;
        f.track.tip_px = axis.point_px + (f.distal_px - axis.point_px).dot(axis.dir) * axis.dir;
      }
    }
  }
  if (options_.camera) {
    for (ShaftFit& f : kept) AddShaftPose3d(*options_.camera, options_.shaft_radius_mm, f.track);
  }
  return kept;
}

TrackedFrame FrangiTracker::track(const cv::Mat& bgr, const cv::Mat&) {
  // The previous pose of each track as a box: from its tip to where its axis leaves the image.
  std::vector<cv::RotatedRect> predicted;
  if (options_.predicted_boxes) {
    const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
    for (const Track& t : tracks_) {
      const Eigen::Vector2d tip = TrackPoint(t.last), up = t.last.axis.dir;
      double length = 0;
      while (length < bgr.cols + bgr.rows) {
        const Eigen::Vector2d q = tip + (length + 2) * up;
        if (!frame.contains(cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y())))) break;
        length += 2;
      }
      const double width = std::abs(t.last.borders[0].signed_distance(tip) - t.last.borders[1].signed_distance(tip));
      if (length < 2 * width || width < 2) continue;
      const Eigen::Vector2d centre = tip + 0.5 * length * up;
      predicted.emplace_back(cv::Point2f(static_cast<float>(centre.x()), static_cast<float>(centre.y())),
                             cv::Size2f(static_cast<float>(length), static_cast<float>(width)),
                             static_cast<float>(std::atan2(up.y(), up.x()) * 180.0 / kPi));
    }
  }
  std::vector<ShaftFit> fits = detect(bgr, predicted);
  const double diagonal = std::hypot(bgr.cols, bgr.rows);
  std::vector<bool> used(fits.size(), false);
  TrackedFrame out;
  // Each existing track takes the candidate most compatible with its previous pose.
  for (Track& t : tracks_) {
    int best = -1;
    double best_cost = 1e300;
    for (size_t i = 0; i < fits.size(); ++i) {
      if (used[i]) continue;
      const double turn = AxisAngle(fits[i].track.axis.dir, t.last.axis.dir) * 180.0 / kPi;
      const double jump = (TrackPoint(fits[i].track) - TrackPoint(t.last)).norm() / diagonal;
      const double axis_offset = std::abs(t.last.axis.signed_distance(fits[i].track.axis.point_px)) / diagonal;
      if (turn > options_.max_turn_deg || std::min(jump, axis_offset) > options_.max_jump_fraction) continue;
      const double cost = turn / options_.max_turn_deg + axis_offset / options_.max_jump_fraction +
                          0.5 * jump / options_.max_jump_fraction;
      if (cost < best_cost) {
        best_cost = cost;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      ++t.misses;
      continue;
    }
    used[static_cast<size_t>(best)] = true;
    t.last = fits[static_cast<size_t>(best)].track;
    t.last.track_id = t.id;
    t.misses = 0;
    out.instruments.push_back(t.last);
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.misses > options_.max_misses; }),
                tracks_.end());
  // New instruments (or re-initialisation) from the remaining candidates, best supported first. More
  // tracks are kept than reported so that a clutter track cannot keep an instrument out.
  for (size_t i = 0; i < fits.size() && static_cast<int>(tracks_.size()) < 3 * options_.max_instruments; ++i) {
    if (used[i] || fits[i].track.confidence < options_.lines.min_confidence) continue;
    Track t{next_id_++, fits[i].track, 0};
    t.last.track_id = t.id;
    tracks_.push_back(t);
    out.instruments.push_back(t.last);
  }
  std::sort(out.instruments.begin(), out.instruments.end(),
            [](const InstrumentTrack& a, const InstrumentTrack& b) { return a.confidence > b.confidence; });
  if (static_cast<int>(out.instruments.size()) > options_.max_instruments) out.instruments.resize(static_cast<size_t>(options_.max_instruments));
  return out;
}

}  // namespace st::vision
