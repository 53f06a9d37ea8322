// One observation of one port at one time: which instrument is in it and where its tip is. The common
// currency between the vision pipeline, ingest, the tool CSV, metrics and the timeline.
// Thread-safety: a plain value.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

namespace st::analytics {

struct InstrumentSample {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

  std::int64_t t_us = 0;   // since the session start, microseconds
  std::string port;        // port name, e.g. "P1"
  std::string code;        // marker code "colour0+colour1"; empty when the port is empty
  std::string instrument;  // catalog name; empty when the port is empty or the code is not in the catalog
  std::string type;        // catalog type (grasper, hook, clip_applier, ...); empty when unknown
  double insertion_mm = kUnknown;
  double tilt_deg = kUnknown;  // angle between instrument axis and trocar axis
  double roll_deg = kUnknown;
  Eigen::Vector3d tip_in_room_mm = Eigen::Vector3d::Constant(kUnknown);
  double confidence = 0.0;     // 0..1
  double gripper_rad = kUnknown;  // jaw opening when known (JIGSAWS, forceps tracker)

  bool present() const { return !code.empty(); }
  bool has_tip() const { return tip_in_room_mm.allFinite(); }
};

}  // namespace st::analytics
