#include "vision/endoscope/insertion_points.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace st::vision {
namespace {

constexpr int kPendingAxesPerMinAxes = 8;
constexpr std::size_t kPendingTracks = 32;

}  // namespace

std::string InsertionPointOptions::Check() const {
  if (!(gate_mm > 0)) return "gate_mm must be positive";
  if (min_axes < 2) return "min_axes must be at least 2";
  if (!(min_spread > 0)) return "min_spread must be positive";
  return "";
}

double DistanceToLine(const Eigen::Vector3d& point, const Line3d& line) {
  const double n = line.dir.norm();
  if (!(n > 0) || !std::isfinite(n)) throw std::invalid_argument("insertion points: an axis has a zero direction");
  const Eigen::Vector3d d = line.dir / n;
  const Eigen::Vector3d r = point - line.point;
  return (r - r.dot(d) * d).norm();
}

void InsertionPoints::Sums::Add(const Line3d& line) {
  const Eigen::Vector3d d = line.dir.normalized();
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
  a += p;
  b += p * line.point;
}

InsertionPoints::InsertionPoints(InsertionPointOptions options) : options_(options) {
  if (const std::string e = options_.Check(); !e.empty()) throw std::invalid_argument("insertion points: " + e);
}

void InsertionPoints::Reset() {
  points_.clear();
  point_sums_.clear();
  point_of_track_.clear();
  pending_.clear();
}

int InsertionPoints::Assign(int track_id, const Line3d& axis) {
  if (!(axis.dir.norm() > 0) || !axis.dir.allFinite() || !axis.point.allFinite())
    throw std::invalid_argument("insertion points: an axis has a zero or non-finite direction or point");
  if (const auto it = point_of_track_.find(track_id); it != point_of_track_.end()) {
    // A living track keeps its point; an axis that no longer passes near it (a bad frame) does not move it.
    const auto k = static_cast<std::size_t>(it->second);
    if (DistanceToLine(points_[k], axis) <= options_.gate_mm) {
      point_sums_[k].Add(axis);
      points_[k] = point_sums_[k].a.ldlt().solve(point_sums_[k].b);
    }
    return it->second;
  }
  int nearest = -1;
  double nearest_mm = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const double d = DistanceToLine(points_[k], axis);
    if (d < nearest_mm) {
      nearest_mm = d;
      nearest = static_cast<int>(k);
    }
  }
  if (nearest >= 0 && nearest_mm <= options_.gate_mm) {
    point_of_track_[track_id] = nearest;
    pending_.erase(track_id);
    return Assign(track_id, axis);
  }
  std::vector<Line3d>& axes = pending_[track_id];
  axes.push_back(axis);
  // Bounded memory over a long video: the latest axes of a track, and the latest tracks (track ids grow).
  if (static_cast<int>(axes.size()) > kPendingAxesPerMinAxes * options_.min_axes) axes.erase(axes.begin());
  if (pending_.size() > kPendingTracks) pending_.erase(pending_.begin());
  if (!pending_.count(track_id)) return -1;
  if (static_cast<int>(axes.size()) < options_.min_axes) return -1;
  const std::optional<LinePivot> fit = PointClosestToLines(axes, options_.min_spread);
  if (!fit || fit->rms_distance > 0.5 * options_.gate_mm) return -1;  // not turning yet, or not one pivot
  Sums sums;
  for (const Line3d& line : axes) sums.Add(line);
  points_.push_back(fit->point);
  point_sums_.push_back(sums);
  const int id = static_cast<int>(points_.size()) - 1;
  point_of_track_[track_id] = id;
  pending_.erase(track_id);
  return id;
}

}  // namespace st::vision
