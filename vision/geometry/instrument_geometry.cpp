#include "vision/geometry/instrument_geometry.h"

#include <cmath>
#include <stdexcept>

namespace st::vision {

std::string InstrumentState::Check() const {
  if (!present) return "";
  if (colour0 < 0 || colour0 > 5 || colour1 < 0 || colour1 > 5) return "disc colours must be palette indices 0..5";
  if (colour0 > colour1) return "disc colour0 must be the lower palette index (half 0)";
  if (!(marker_radius_mm > 1.5)) return "marker_radius_mm must exceed the 1.5 mm rim";
  if (!(shaft_diameter_mm > 0) || shaft_diameter_mm >= 2 * marker_radius_mm) return "shaft_diameter_mm must be in (0, disc diameter)";
  if (!(marker_to_tip_mm > 0)) return "marker_to_tip_mm must be positive";
  if (!(insertion_mm >= -marker_to_tip_mm && insertion_mm < marker_to_tip_mm)) return "insertion_mm must keep the disc above the pivot";
  if (!(std::abs(tilt_x_rad) < 1.0 && std::abs(tilt_y_rad) < 1.0)) return "tilt angles must be under 1 rad";
  if (!std::isfinite(roll_rad)) return "roll_rad must be finite";
  return "";
}

InstrumentPoseInTrocar PoseInTrocar(const InstrumentState& state) {
  if (auto e = state.Check(); !e.empty()) throw std::invalid_argument("instrument state: " + e);
  InstrumentPoseInTrocar p;
  p.axis_u = Eigen::Vector3d(std::tan(state.tilt_x_rad), std::tan(state.tilt_y_rad), 1.0).normalized();
  const double s = state.marker_to_tip_mm - state.insertion_mm;
  p.disc_centre = s * p.axis_u;
  p.tip = -state.insertion_mm * p.axis_u;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e0 = (x - x.dot(p.axis_u) * p.axis_u).normalized();
  const Eigen::Vector3d e1 = p.axis_u.cross(e0);
  p.half0_dir = std::cos(state.roll_rad) * e0 + std::sin(state.roll_rad) * e1;
  p.tilt_rad = std::acos(std::min(1.0, p.axis_u.z()));
  return p;
}

}  // namespace st::vision
