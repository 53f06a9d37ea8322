// Trocar and instrument motion that looks like a task: the trocar pivots about its incision point, the
// instrument slides in and out, tilts a little in the port and rolls, along smooth-and-economical or
// hesitant-and-tremulous paths.
//
// Paths are sums of a few seeded low-frequency sinusoids (the intent), passed through a progress
// function: smooth keeps progress linear in time; hesitant makes it stop and go (pauses, small reversals)
// and adds physiological tremor (8-12 Hz, ~0.3 degrees, 0.5 mm) and slow drift corrections.
// The trocar frame: origin at the pivot, z out of the patient (towards the ceiling, room -z), x towards
// the camera mount. room_from_trocar = [R | pivot], R = Rz(spin) Rx(tilt_x) Ry(tilt_y) diag(1, -1, -1).
//
// Thread-safety: pure functions of their options.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "vision/geometry/instrument_geometry.h"

namespace st::vision {

enum class MotionProfile { kSmooth, kHesitant };

struct TrocarMotionOptions {
  // Incision point in the room, mm: 1.49 m below the poster centre puts the default rig's camera 1.4 m
  // below it, inside the 1.1-1.7 m of the standard conditions.
  Eigen::Vector3d pivot_in_room = Eigen::Vector3d(0, 0, 1490);
  double max_tilt_deg = 18.0;     // trocar axis from vertical, per axis
  double spin_deg = 0.0;          // mean rotation of the trocar about its axis
  double spin_range_deg = 30.0;   // how far it turns during the sequence
  double fps = 30.0;
  MotionProfile profile = MotionProfile::kSmooth;
  // Instrument: its catalog geometry and how it moves in the port.
  InstrumentState instrument;     // colours and lengths; insertion, tilt and roll are overwritten
  double insertion_min_mm = 80.0, insertion_max_mm = 220.0;
  double max_instrument_tilt_deg = 2.5;
  std::uint64_t seed = 1;
  std::string Check() const;
};

struct TrocarMotionSample {
  double t_s = 0.0;
  Eigen::Isometry3d room_from_trocar = Eigen::Isometry3d::Identity();
  InstrumentState instrument;
};

std::vector<TrocarMotionSample> GenerateTrocarMotion(const TrocarMotionOptions& options, int frames);

// The trocar's rotation for the angles above.
Eigen::Matrix3d TrocarRotation(double spin_rad, double tilt_x_rad, double tilt_y_rad);

}  // namespace st::vision
