// What happens at one simulated port, as a function of session time: where the trocar is (it follows the
// instrument's tip, pivoting about the incision) and which instrument is in it, how deep, tilted and
// rolled. The renderer draws a port's frame from this state, and the demo's test reads the same state
// back as the ground truth of what the trackers should have found.
//
// Geometry: the trocar axis z points from the tip through the pivot (out of the patient, up towards the
// ceiling); its x axis, where the camera is mounted, points along the axis's lean, so that the camera's own
// 12-degree tilt towards the axis brings its view back towards the vertical.
// Thread-safety: PortScript implementations are immutable after construction; at() is const and may be
// called from several threads.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytics/timeline/cholecystectomy_simulator.h"
#include "vision/geometry/instrument_geometry.h"
#include "vision/rig/instrument_catalog.h"

namespace st::server::demo {

struct PortState {
  Eigen::Isometry3d room_from_trocar = Eigen::Isometry3d::Identity();
  std::optional<vision::InstrumentState> instrument;  // nothing: the port is empty
  std::string code;                                   // "red+blue", empty when the port is empty
  // The tip in the room, mm (meaningful when an instrument is in).
  Eigen::Vector3d tip_in_room() const;
};

class PortScript {
 public:
  virtual ~PortScript() = default;
  virtual PortState at(std::int64_t t_us) const = 0;
  virtual std::int64_t end_us() const = 0;  // the session's last moment
};

// The trocar pose that puts an instrument tip at tip_in_room, pivoting at pivot_in_room.
Eigen::Isometry3d TrocarTowards(const Eigen::Vector3d& pivot_in_room, const Eigen::Vector3d& tip_in_room);

// A port's place in the room: its incision and where its instrument's tip works.
struct PortPlace {
  std::string port;
  Eigen::Vector3d pivot_in_room = Eigen::Vector3d(0, 0, 1490);
  Eigen::Vector3d work_in_room = Eigen::Vector3d(0, 0, 1650);  // centre of the tip's motion
};

// The ports of an operating room: P1 (left, retracting grasper), P2 (right, the operating port), P3
// (umbilical), P4 (epigastric, liver retractor), placed within 150 mm of the poster's centre.
std::vector<PortPlace> OperatingRoomPorts(int count);

// One port of a simulated cholecystectomy: the simulator's intervals of this port say which instrument is
// in it; the trocar follows one continuous motion (the tip wandering ~10 mm about the port's work point,
// the liver retractor's port P4 half that), so nothing jumps when instruments are exchanged; still
// windows freeze that motion (a retractor holding the liver without moving).
class ProcedurePortScript final : public PortScript {
 public:
  struct StillWindow {
    std::int64_t from_us = 0, to_us = 0;
  };
  ProcedurePortScript(PortPlace place, std::vector<analytics::PortInterval> intervals, vision::InstrumentCatalog catalog,
                      std::int64_t end_us, std::uint64_t seed, std::vector<StillWindow> still = {});
  PortState at(std::int64_t t_us) const override;
  std::int64_t end_us() const override { return end_us_; }

 private:
  PortPlace place_;
  std::vector<analytics::PortInterval> intervals_;  // of this port, sorted by start
  vision::InstrumentCatalog catalog_;
  std::int64_t end_us_;
  std::uint64_t seed_;
  std::vector<StillWindow> still_;
};

// A tip path sampled densely (sample_hz), read with linear interpolation; held at its ends.
struct TipPath {
  double sample_hz = 100.0;
  std::vector<Eigen::Vector3d> tip_in_room;
  Eigen::Vector3d at(std::int64_t t_us) const;
  std::int64_t end_us() const;
};

// One hand of a training task: a two-colour grasper whose tip follows a path; it rolls slowly as the
// trainee turns the handle.
class TrainingPortScript final : public PortScript {
 public:
  TrainingPortScript(PortPlace place, TipPath path, vision::CatalogInstrument instrument, std::int64_t end_us);
  PortState at(std::int64_t t_us) const override;
  std::int64_t end_us() const override { return end_us_; }

 private:
  PortPlace place_;
  TipPath path_;
  vision::CatalogInstrument instrument_;
  std::int64_t end_us_;
};

}  // namespace st::server::demo
