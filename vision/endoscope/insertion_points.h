// Instruments told apart by where they enter the body, after Agustinos and Voros: an instrument pivots about
// its trocar's insertion point, so its 3D axes over time all pass (nearly) through one point. The point of a
// set of axes is the one closest to all of them (PointClosestToLines, vision/geometry/pivot_fit.h:
// (sum P_i) x = sum P_i p_i with P_i = I - d_i d_i^T), and the axes must turn for it to be determined.
//
// A track (new, or the same instrument found again after a loss under a new track id) takes the insertion
// point its axis passes closest to, within gate_mm. Axes of a track that fit no known point gather until
// they determine a point of their own (min_axes, min_spread), which becomes a new insertion point. A track
// keeps its insertion point while it lives, and its axes keep refining that point.
//
// Frame: any frame fixed to the patient. A laparoscope held still gives its camera frame; one that moves
// needs its tracked pose (room_from_camera) applied to the axes first.
//
// Thread-safety: an InsertionPoints object holds the state of one video stream; use it from one thread.
#pragma once
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "vision/geometry/pivot_fit.h"

namespace st::vision {

struct InsertionPointOptions {
  // An axis belongs to an insertion point it passes within this distance of, mm. Ports on an abdomen are
  // several centimetres apart, and a monocular 3D axis at 50-150 mm is a few millimetres off.
  double gate_mm = 12.0;
  // Axes a new point needs before it counts: half a second at 30 Hz, enough to average their noise.
  int min_axes = 15;
  // Smallest angular spread of those axes (PointClosestToLines' spread; 2e-3 is about 2.5 degrees): an
  // instrument that has not turned does not say where it pivots.
  double min_spread = 2e-3;
  std::string Check() const;
};

class InsertionPoints {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit InsertionPoints(InsertionPointOptions options = {});
  // The insertion point (index into points()) of track_id, given its axis this frame; -1 while its axes
  // do not yet determine one. Throws std::invalid_argument for a zero direction.
  int Assign(int track_id, const Line3d& axis);
  // Known insertion points, mm, in the axes' frame, by index.
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  void Reset();

 private:
  struct Sums {  // the normal equations of PointClosestToLines, accumulated
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    void Add(const Line3d& line);
  };
  InsertionPointOptions options_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Sums> point_sums_;
  std::map<int, int> point_of_track_;
  std::map<int, std::vector<Line3d>> pending_;  // axes of tracks without a point yet
};

// Distance, mm, from point to the line.
double DistanceToLine(const Eigen::Vector3d& point, const Line3d& line);

}  // namespace st::vision
