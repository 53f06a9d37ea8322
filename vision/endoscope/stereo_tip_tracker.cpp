#include "vision/endoscope/stereo_tip_tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/shaft_pose_3d.h"

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

ImageLine AxisOf(const ShaftPair& p) {
  ImageLine axis;
  axis.point_px = 0.5 * (p.borders[0].point_px + p.borders[1].point_px);
  axis.dir = (p.borders[0].dir + p.borders[1].dir).normalized();
  return axis;
}

// Unit normal of the plane through a camera centre and an image line, in that camera's frame.
Eigen::Vector3d PlaneNormal(const PinholeCamera& camera, const ImageLine& line) {
  const Eigen::Vector3d a = camera.ray(line.point_px), b = camera.ray(line.point_px + 0.1 * camera.width * line.dir);
  return a.cross(b).normalized();
}

// The tip as one physical point of both channels. Each channel's tip is found on its own and the two may
// sit at different places along the shaft (a specular, a jaw edge), which a 5 mm baseline turns into
// centimetres of depth. The axis lines, by contrast, agree: each spans a plane through its camera centre
// that holds the 3D axis. So the left tip's ray is cut with the right axis plane, the right tip's ray with
// the left axis plane, and the tip is the mean of both cuts (each on the 3D axis, at its own channel's tip).
// The cut is ill-conditioned when the axis plane is close to the tip's epipolar plane (the plane of both
// camera centres and the ray: a shaft along the epipolar lines); then nullopt, and the caller
// triangulates the tips as they are.
std::optional<Eigen::Vector3d> TipOnAxes(const StereoCamera& stereo, const Eigen::Vector2d& left_tip,
                                         const Eigen::Vector2d& right_tip, const ImageLine& left_axis,
                                         const ImageLine& right_axis, double min_epipolar_deg) {
  const Eigen::Isometry3d left_from_right = stereo.right_from_left.inverse();
  const Eigen::Vector3d cr = left_from_right.translation();
  const Eigen::Vector3d nl = PlaneNormal(stereo.left, left_axis);
  const Eigen::Vector3d nr = left_from_right.linear() * PlaneNormal(stereo.right, right_axis);
  const Eigen::Vector3d dl = stereo.left.ray(left_tip).normalized();
  const Eigen::Vector3d dr = (left_from_right.linear() * stereo.right.ray(right_tip)).normalized();
  const double min_sin = std::sin(min_epipolar_deg * kPi / 180.0);
  const Eigen::Vector3d epipolar_l = dl.cross(cr).normalized(), epipolar_r = dr.cross(cr).normalized();
  if (epipolar_l.cross(nr).norm() < min_sin || epipolar_r.cross(nl).norm() < min_sin) return std::nullopt;
  const double sl = nr.dot(cr) / nr.dot(dl);   // nr . (sl dl - cr) = 0
  const double sr = -nl.dot(cr) / nl.dot(dr);  // nl . (cr + sr dr) = 0
  if (!(sl > 0) || !(sr > 0)) return std::nullopt;
  return 0.5 * (sl * dl + cr + sr * dr);
}

}  // namespace

std::string StereoTipTrackerOptions::Check() const {
  if (auto e = pairs.Check(); !e.empty()) return "pairs: " + e;
  if (!(max_angle_diff_deg > 0)) return "max_angle_diff_deg must be positive";
  if (!(max_row_diff_fraction > 0)) return "max_row_diff_fraction must be positive";
  if (max_instruments < 1) return "max_instruments must be at least 1";
  if (max_misses < 0) return "max_misses must not be negative";
  if (!(hough_width_px >= 64)) return "hough_width_px must be at least 64";
  if (!(max_width_ratio > 1)) return "max_width_ratio must be above 1";
  if (!(min_epipolar_deg > 0 && min_epipolar_deg < 90)) return "min_epipolar_deg must be in (0, 90)";
  if (auto e = head.Check(); !e.empty()) return "head: " + e;
  if (auto e = pair_check.Check(); !e.empty()) return "pair_check: " + e;
  if (auto e = disparity.Check(); !e.empty()) return "disparity: " + e;
  return "";
}

StereoTipTracker::StereoTipTracker(StereoCamera stereo, StereoTipTrackerOptions options)
    : stereo_(std::move(stereo)), options_(std::move(options)) {
  if (auto e = stereo_.Check(); !e.empty()) throw std::invalid_argument("StereoCamera: " + e);
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("StereoTipTrackerOptions: " + e);
}

void StereoTipTracker::reset() { tracks_.clear(); }

TrackedFrame StereoTipTracker::track(const cv::Mat& left, const cv::Mat& right) {
  auto check = [](const cv::Mat& image, const PinholeCamera& camera, const char* name) {
    if (image.empty() || image.depth() != CV_8U) throw std::invalid_argument(std::string(name) + " frame is empty or not 8-bit");
    if (image.cols != camera.width || image.rows != camera.height) {
      throw std::invalid_argument(std::string(name) + " frame is " + std::to_string(image.cols) + "x" +
                                  std::to_string(image.rows) + ", the camera " + std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height));
    }
  };
  check(left, stereo_.left, "left");
  check(right, stereo_.right, "right");
  const double diagonal = std::hypot(left.cols, left.rows);

  // Each track searches near its prior in both channels; remaining slots search from the image centre.
  struct Found {
    ShaftPair l, r;
    int track;  // index into tracks_, -1 for a new one
  };
  std::vector<Found> found;
  auto match = [&](const std::vector<ShaftPair>& ls, const std::vector<ShaftPair>& rs, int track,
                   const std::vector<Found>& taken) -> std::optional<Found> {
    for (const ShaftPair& l : ls) {
      bool used = false;
      // Another pair of a shaft already taken: its axis nearly parallel and within the taken strip (a
      // shorter segment of the same border pairs with the other border again).
      for (const Found& f : taken) {
        const ImageLine a = AxisOf(f.l), b = AxisOf(l);
        const bool parallel = std::abs(a.dir.dot(b.dir)) > std::cos(options_.pairs.max_pair_angle_deg * kPi / 180.0);
        used = used || (f.l.tip_px - l.tip_px).norm() < 0.5 * l.separation_px ||
               (parallel && std::abs(a.signed_distance(b.point_px)) < 0.5 * (f.l.separation_px + l.separation_px));
      }
      if (used) continue;
      const ImageLine al = AxisOf(l);
      const Eigen::Vector2d ul = stereo_.left.undistort_px(l.tip_px);
      // Of the right pairs within the angle and row limits, the one most alike in angle, row and width
      // (both channels see the shaft at nearly the same depth, so at nearly the same width): the first
      // admissible one is often a jaw edge or shadow paired with one shaft border.
      const ShaftPair* best = nullptr;
      double best_cost = 1e300;
      for (const ShaftPair& r : rs) {
        const ImageLine ar = AxisOf(r);
        const double angle = std::acos(std::clamp(std::abs(al.dir.dot(ar.dir)), 0.0, 1.0)) * 180.0 / kPi;
        if (angle > options_.max_angle_diff_deg) continue;
        const Eigen::Vector2d ur = stereo_.right.undistort_px(r.tip_px);
        const double row = std::abs(ul.y() - ur.y()) / (options_.max_row_diff_fraction * left.rows);
        if (row > 1.0) continue;
        const double width = std::abs(std::log(std::max(r.separation_px, 1e-6) / std::max(l.separation_px, 1e-6)));
        const double cost = angle / options_.max_angle_diff_deg + row + width / std::log(options_.max_width_ratio);
        if (width > std::log(options_.max_width_ratio) || cost >= best_cost) continue;
        best_cost = cost;
        best = &r;
      }
      if (best) return Found{l, *best, track};
    }
    return std::nullopt;
  };
  // Segments on reduced images, in full-image pixels.
  const int factor = std::max(1, static_cast<int>(std::lround(left.cols / options_.hough_width_px)));
  auto segments_of = [&](const cv::Mat& image) {
    if (factor == 1) return DetectEdgeSegments(image, options_.pairs);
    cv::Mat small;
    cv::resize(image, small, cv::Size(image.cols / factor, image.rows / factor), 0, 0, cv::INTER_AREA);
    auto segments = DetectEdgeSegments(small, options_.pairs);
    const Eigen::Vector2d offset = Eigen::Vector2d::Constant(0.5 * (factor - 1));
    for (auto& s : segments) {
      s.a = factor * s.a + offset;
      s.b = factor * s.b + offset;
    }
    return segments;
  };
  const auto left_segments = segments_of(left);
  const auto right_segments = segments_of(right);
  auto shafts = [&](std::vector<ShaftPair> pairs, const cv::Mat& image) {
    // The pairs bounding a shaft first, each group still longest first: when a border is lost against
    // something as dark as the shaft (blood, shadow), a border and the highlight stripe is all there is.
    if (options_.check_pairs) {
      std::stable_partition(pairs.begin(), pairs.end(),
                            [&](const ShaftPair& p) { return PairBoundsShaft(image, p, options_.pair_check); });
    }
    return pairs;
  };
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const auto ls = shafts(PairSegments(left_segments, left.size(), options_.pairs, tracks_[i].left_tip), left);
    const auto rs = shafts(PairSegments(right_segments, right.size(), options_.pairs, tracks_[i].right_tip), right);
    if (auto f = match(ls, rs, static_cast<int>(i), found)) found.push_back(*f);
  }
  if (static_cast<int>(found.size()) < options_.max_instruments) {
    const auto ls = shafts(PairSegments(left_segments, left.size(), options_.pairs), left);
    const auto rs = shafts(PairSegments(right_segments, right.size(), options_.pairs), right);
    while (static_cast<int>(found.size()) < options_.max_instruments) {
      auto f = match(ls, rs, -1, found);
      if (!f) break;
      found.push_back(*f);
    }
  }

  std::vector<bool> seen(tracks_.size(), false);
  TrackedFrame out;
  for (Found f : found) {
    InstrumentTrack t;
    t.axis = AxisOf(f.l);
    t.axis.point_px = f.l.tip_px;
    t.borders = f.l.borders;
    t.tip_px = f.l.tip_px;
    if (options_.refine) {
      // Both channels to sub-pixel; the right channel's refined axis and tip replace its pair's.
      InstrumentTrack r;
      r.axis = AxisOf(f.r);
      r.axis.point_px = f.r.tip_px;
      r.borders = f.r.borders;
      r.tip_px = f.r.tip_px;
      if (RefineBorders(left, 1.0, options_.refine_options, t) && RefineBorders(right, 1.0, options_.refine_options, r)) {
        f.l.tip_px = t.tip_px;
        f.l.borders = t.borders;
        f.r.tip_px = r.tip_px;
        f.r.borders = r.borders;
      } else {
        t.axis = AxisOf(f.l);
        t.axis.point_px = f.l.tip_px;
        t.borders = f.l.borders;
        t.tip_px = f.l.tip_px;
      }
    }
    t.confidence = std::clamp(f.l.length_px / diagonal, 0.0, 1.0);
    const Eigen::Vector2d left_shaft_end = f.l.tip_px, right_shaft_end = f.r.tip_px;
    std::optional<TipDepth> matched;
    if (options_.match_head) {
      if (auto head = FindHeadEnd(left, t, options_.head)) {
        matched = MatchTipDepth(stereo_, left, right, t, *head, options_.disparity);
        if (matched) t.axis.point_px = t.tip_px = f.l.tip_px = head->tip_px;
      }
    }
    // Depth: a fitted model when given, else the head's match, else triangulation.
    if (matched && !options_.depth_model) {
      t.tip_in_camera_mm = matched->tip_in_left_mm;
      f.r.tip_px = matched->right_tip_px;
    } else if (options_.depth_model) {
      if (matched) f.r.tip_px = matched->right_tip_px;
      const double disparity = (f.l.tip_px - f.r.tip_px).norm();
      if (auto z = options_.depth_model->depth_mm(f.l.tip_px, disparity); z && *z > 0) {
        t.tip_in_camera_mm = PointFromDepth(stereo_.left, f.l.tip_px, *z);
      }
    } else {
      t.tip_in_camera_mm =
          TipOnAxes(stereo_, f.l.tip_px, f.r.tip_px, AxisOf(f.l), AxisOf(f.r), options_.min_epipolar_deg);
      if (t.tip_in_camera_mm) {
        // Both channels report the projections of the one 3D tip.
        t.axis.point_px = t.tip_px = f.l.tip_px = stereo_.left.project(*t.tip_in_camera_mm);
        f.r.tip_px = stereo_.right.project(stereo_.right_from_left * *t.tip_in_camera_mm);
      } else {
        t.tip_in_camera_mm = TriangulateMidpoint(stereo_, f.l.tip_px, f.r.tip_px);
      }
    }
    // Outside the depth range searched by the match, a depth is a mismatch of the fallbacks (the shaft's
    // ends of two different things): no 3D tip rather than one metres away.
    if (t.tip_in_camera_mm &&
        !(t.tip_in_camera_mm->z() >= options_.disparity.min_depth_mm && t.tip_in_camera_mm->z() <= options_.disparity.max_depth_mm)) {
      t.tip_in_camera_mm.reset();
    }
    t.right_tip_px = f.r.tip_px;
    // 3D axis: the planes of both channels' axis lines meet in it.
    const Eigen::Vector3d nl = PlaneNormal(stereo_.left, AxisOf(f.l));
    const Eigen::Isometry3d left_from_right = stereo_.right_from_left.inverse();
    const Eigen::Vector3d nr = left_from_right.linear() * PlaneNormal(stereo_.right, AxisOf(f.r));
    Eigen::Vector3d e = nl.cross(nr);
    if (e.norm() > 1e-6 && t.tip_in_camera_mm) {
      e.normalize();
      const Eigen::Vector3d ahead = *t.tip_in_camera_mm + 10.0 * e;
      if (ahead.z() > 0 && (stereo_.left.project(ahead) - t.tip_px).dot(t.axis.dir) < 0) e = -e;
      t.axis_dir_in_camera = e;
      t.axis_point_in_camera_mm = t.tip_in_camera_mm;
    }
    if (f.track >= 0) {
      Track& tr = tracks_[static_cast<size_t>(f.track)];
      tr.left_tip = left_shaft_end;
      tr.right_tip = right_shaft_end;
      tr.misses = 0;
      seen[static_cast<size_t>(f.track)] = true;
      t.track_id = tr.id;
    } else {
      tracks_.push_back({next_id_, left_shaft_end, right_shaft_end, 0});
      seen.push_back(true);
      t.track_id = next_id_++;
    }
    out.instruments.push_back(t);
  }
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!seen[i]) ++tracks_[i].misses;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.misses > options_.max_misses; }),
                tracks_.end());
  return out;
}

}  // namespace st::vision
