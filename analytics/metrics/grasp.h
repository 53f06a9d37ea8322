// Grasps from the jaw opening (InstrumentSample::gripper_rad: the forceps tracker, JIGSAWS), with
// hysteresis so that tracking noise around one threshold does not count as many grasps:
//   the jaws are closed once g < close_below_rad, open once g > open_above_rad, and keep their state in
//   between; a grasp is a closing that follows an opening (jaws that enter closed are not grasping) and
//   lasts until the next opening or the end of the track; grasps shorter than min_grasp_s are dropped.
//   A gap in the signal (known readings farther apart than max_gap_s) forgets the state; unknown readings
//   in between (frames the forceps tracker lost) neither keep nor break it.
//   grasps          number of grasps, count
//   grasp_time_s    total duration of the grasps, s
//   mean_grasp_s    grasp_time_s / grasps, s (0 without grasps)
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::analytics {

struct GraspOptions {
  // Closed below 10 degrees, open above 20: a grasper on tissue stays a few degrees open, the forceps
  // tracker's opening error is ~5 degrees median, so the 10 degree band rides out its noise.
  double close_below_rad = 0.1745;
  double open_above_rad = 0.3491;
  // Shortest grasp, s: a real grasp holds for at least a few frames at 30 Hz.
  double min_grasp_s = 0.2;
  // Longest spacing of known readings, s, across which the state is kept: a forceps tracker loses a few
  // frames now and then, and the jaws do not grasp and let go within half a second unseen.
  double max_gap_s = 0.5;
  std::string Check() const;
};

struct GraspInterval {
  std::int64_t begin_us = 0, end_us = 0;
};

struct GraspMetrics {
  int grasps = 0;
  double grasp_time_s = 0, mean_grasp_s = 0;
  std::vector<GraspInterval> intervals;
};

// t_us non-decreasing, gripper_rad NaN where unknown, equal lengths; throws std::invalid_argument
// otherwise or when the options fail Check().
GraspMetrics ComputeGrasps(const std::vector<std::int64_t>& t_us, const std::vector<double>& gripper_rad, const GraspOptions& options = {});

// The grasps of one port's samples (other ports are ignored; the samples of the port in time order).
GraspMetrics ComputeGrasps(const std::vector<InstrumentSample>& samples, const std::string& port, const GraspOptions& options = {});

}  // namespace st::analytics
