// A track resampled to a uniform rate, cut at gaps and smoothed: the input every dexterity metric reads.
//
// Resampling: each run of observations whose spacing stays within max_gap_s becomes one segment, sampled
// at rate_hz from its first observation by linear interpolation (axis: interpolated then renormalised).
// Gaps longer than max_gap_s (instrument out, marker lost) are not bridged: metrics sum over segments and
// never invent travel across a gap. Smoothing: the zero-phase Butterworth of butterworth.h with cut-off
// smoothing_cutoff_hz on tip, insertion, gripper and axis (an axis given by a pivot is recomputed from the
// smoothed tip instead); the unsmoothed resampled tip is kept for the
// tremor measure, which needs the frequencies smoothing removes.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analytics/trajectory/track.h"

namespace st::analytics {

struct TrajectoryOptions {
  // Uniform rate, Hz. 30 Hz is the trocar camera's frame rate and JIGSAWS's, so metrics of either source
  // and of faster devices are computed on the same grid and stay comparable.
  double rate_hz = 30.0;
  // Longest interval, seconds, bridged by interpolation. Half a second covers dropped frames and short
  // marker occlusions; longer means the instrument was out or lost.
  double max_gap_s = 0.5;
  // Shortest segment kept, seconds; shorter runs are too brief for derivatives up to jerk.
  double min_segment_s = 0.3;
  // Smoothing cut-off, Hz. Voluntary hand motion lies below ~5 Hz, physiological tremor at 8-12 Hz and
  // tracking noise above; 6 Hz keeps the first and removes the rest. Must be below rate_hz / 2.
  double smoothing_cutoff_hz = 6.0;
  std::string Check() const;  // empty when usable
};

struct TrajectorySegment {
  std::int64_t t0_us = 0;     // time of sample 0; sample k is at t0_us + k / rate_hz
  Eigen::Matrix3Xd tip_mm;    // smoothed tip positions
  Eigen::Matrix3Xd raw_tip_mm;  // resampled, unsmoothed
  Eigen::VectorXd insertion_mm;  // NaN where unknown
  Eigen::VectorXd gripper_rad;   // NaN where unknown
  Eigen::Matrix3Xd axis;         // unit axis, NaN columns where unknown
  Eigen::Index size() const { return tip_mm.cols(); }
};

struct Trajectory {
  std::string port, code, instrument;
  double rate_hz = 30.0;
  std::int64_t first_t_us = 0, last_t_us = 0;  // first and last observation of the instrument
  std::vector<TrajectorySegment> segments;
  double duration_s() const { return static_cast<double>(last_t_us - first_t_us) * 1e-6; }
  Eigen::Index samples() const;
};

// Resamples and smooths a track; throws std::invalid_argument when the options fail Check().
// A track with no usable segment gives a trajectory with no segments.
Trajectory BuildTrajectory(const InstrumentTrack& track, const TrajectoryOptions& options = {});

}  // namespace st::analytics
