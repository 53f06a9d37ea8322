// The jaw opening of a laparoscope's forceps tracker (vision/forceps) as the gripper signal of an instrument
// track. A vision reading can be wrong for a frame (a mirror 3D fit, open jaws read as closed), and one
// such frame would count as a grasp (metrics/grasp.h), so each reading is first replaced by the median of
// the known readings among the median_readings around it. The filtered readings are then sampled at the
// track's times by linear interpolation between the two readings around each time, when both exist and
// lie at most max_gap_s apart; elsewhere (instrument lost, before the first or after the last reading, a
// long gap) the gripper stays unknown, so grasps are counted only where the jaws were seen.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analytics/trajectory/track.h"

namespace st::analytics {

struct GripperSignal {
  std::vector<std::int64_t> t_us;   // increasing, on the track's clock
  std::vector<double> opening_rad;  // NaN where the tracker lost the instrument
};

struct GripperAttachOptions {
  // Longest span between two readings, s, that the opening is interpolated across: three frames at 30 Hz
  // ride out one or two lost frames, while a longer loss may hide a grasp.
  double max_gap_s = 0.1;
  // Readings (odd) of the running median: 5 removes up to two consecutive wrong frames and moves no edge of
  // a monotone opening or closing; 1 turns the filter off.
  int median_readings = 5;
  std::string Check() const;
};

// Sets track.gripper_rad at every sample; returns how many samples received a known opening. Throws
// std::invalid_argument when the options fail Check() or the signal's times are not increasing or its
// columns differ in length.
std::size_t AttachGripper(InstrumentTrack& track, const GripperSignal& signal, const GripperAttachOptions& options = {});

}  // namespace st::analytics
