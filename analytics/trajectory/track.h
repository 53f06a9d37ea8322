// The raw, irregularly sampled record of one instrument: what an importer or the sample stream knows,
// before resampling. Tracks are built from InstrumentSample streams (one per port and marker code) or
// directly by importers that know more (JIGSAWS gives the tool orientation).
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::analytics {

struct InstrumentTrack {
  std::string port;        // port or arm name ("P1", "PSM1")
  std::string code;        // marker code, or a name when there is no marker
  std::string instrument;  // catalog name when known
  std::vector<std::int64_t> t_us;              // non-decreasing, since the session start
  std::vector<Eigen::Vector3d> tip_mm;         // tip in the room (or robot base) frame, finite
  std::vector<double> insertion_mm;            // NaN where unknown
  std::vector<double> gripper_rad;             // NaN where unknown
  std::vector<Eigen::Vector3d> axis;           // unit instrument axis, NaN where unknown
  // The trocar pivot when known: the axis is then the unit vector from the (smoothed) tip to it, and
  // `axis` is not read.
  std::optional<Eigen::Vector3d> pivot_mm;

  std::size_t size() const { return t_us.size(); }
  void reserve(std::size_t n);
  void shrink_to_fit();
  // Appends one observation; throws std::invalid_argument when time goes backwards or the tip is not finite.
  void push(std::int64_t t, const Eigen::Vector3d& tip, double insertion = InstrumentSample::kUnknown,
            double gripper = InstrumentSample::kUnknown,
            const Eigen::Vector3d& unit_axis = Eigen::Vector3d::Constant(InstrumentSample::kUnknown));
};

// Groups samples into one track per (port, code) in order of first appearance, skipping samples of empty
// ports and samples without a tip. When insertion depths are known, the pivot is estimated (EstimatePivot)
// and gives the instrument axis. Throws std::invalid_argument naming the sample index when time goes
// backwards within a port.
std::vector<InstrumentTrack> TracksFromSamples(const std::vector<InstrumentSample>& samples);

// The pivot p (trocar entry point, the instrument's centre of rotation) that best satisfies
// |tip_i - p| = insertion_i over the track, by linear least squares on
//   2 tip_i . p - c = |tip_i|^2 - insertion_i^2,  c = |p|^2 treated as a fourth unknown.
// Returns false when fewer than 8 samples have a depth or the tips span too little space to fix p.
bool EstimatePivot(const InstrumentTrack& track, Eigen::Vector3d& pivot_mm);

}  // namespace st::analytics
