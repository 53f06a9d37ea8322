// The forceps instrument's geometry as the instrument catalogue gives it, which the tracker's image
// geometry follows: a shaft of radius r, an optional clevis (the steel section between the shaft's end and
// the jaws' pivot, the joint) and two jaws of length L from the pivot whose radius may taper from the
// joint to the tip (the renderer's model, laparoscope_renderer.h). The toy grasper the renderer draws by
// default (12 mm jaws of 1.125 mm radius, no clevis, 2.5 mm shaft radius) is the default.
// What follows from it: the joint lies a clevis length ahead of where the shaft's dark silhouette ends (the
// toy's joint is that end), the shaft's straight silhouette starts past the clevis, and a jaw's tip is the
// centre of its rounded end, a tip radius short of where the jaw meets the tissue.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <string>

#include "vision/render/laparoscope_renderer.h"

namespace st::vision {

struct ForcepsInstrumentGeometry {
  double jaw_length_mm = 12.0;            // pivot to tip
  double shaft_radius_mm = 2.5;
  double clevis_length_mm = 0.0;          // 0: the shaft runs to the joint
  double jaw_radius_at_joint_mm = 1.125;  // toy: 0.45 of the shaft radius all along
  double jaw_radius_at_tip_mm = 1.125;
  double max_opening_rad = 1.2;           // the hinge's widest opening (graspers and dissectors ~70 degrees)
  // Mean jaw radius over its length, mm.
  double MeanJawRadiusMm() const { return 0.5 * (jaw_radius_at_joint_mm + jaw_radius_at_tip_mm); }
  std::string Check() const;
};

// The geometry of a renderer's instrument (what a catalogue entry of it would say).
ForcepsInstrumentGeometry InstrumentGeometryOf(const LaparoscopeInstrument& instrument);

}  // namespace st::vision
