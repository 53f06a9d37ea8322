#include "vision/forceps/instrument_geometry.h"

namespace st::vision {

std::string ForcepsInstrumentGeometry::Check() const {
  if (!(jaw_length_mm > 1 && jaw_length_mm < 60)) return "jaw_length_mm must be in (1, 60)";
  if (!(shaft_radius_mm > 0.2 && shaft_radius_mm < 10)) return "shaft_radius_mm must be in (0.2, 10)";
  if (!(clevis_length_mm >= 0 && clevis_length_mm < 3 * jaw_length_mm)) return "clevis_length_mm must be in [0, 3 jaw lengths)";
  if (!(jaw_radius_at_joint_mm > 0 && jaw_radius_at_tip_mm > 0 && jaw_radius_at_joint_mm < 0.4 * jaw_length_mm &&
        jaw_radius_at_tip_mm < 0.4 * jaw_length_mm))
    return "jaw radii must be positive and below 0.4 jaw lengths";
  if (!(max_opening_rad > 0.1 && max_opening_rad < 3.1)) return "max_opening_rad must be in (0.1, 3.1)";
  return "";
}

ForcepsInstrumentGeometry InstrumentGeometryOf(const LaparoscopeInstrument& instrument) {
  ForcepsInstrumentGeometry g;
  g.jaw_length_mm = instrument.jaw_length_mm;
  g.shaft_radius_mm = instrument.shaft_radius_mm;
  g.clevis_length_mm = instrument.appearance.clevis_length_mm;
  g.jaw_radius_at_joint_mm = instrument.appearance.jaw_radius_at_joint * instrument.shaft_radius_mm;
  g.jaw_radius_at_tip_mm = instrument.appearance.jaw_radius_at_tip * instrument.shaft_radius_mm;
  return g;
}

}  // namespace st::vision
