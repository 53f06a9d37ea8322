// The forceps tracker's instrument geometry (vision/forceps/instrument_geometry.h, SetForcepsInstrument):
// the stages' geometry follows the catalogue's instrument rather than the toy grasper's constants.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/forceps_tracker.h"

using namespace st::vision;

TEST_CASE("forceps instrument geometry sets the tracker stages' lengths and widths", "[vision][forceps]") {
  ForcepsTrackerOptions toy;
  toy.camera = ForcepsCamera();
  const ForcepsTrackerOptions defaults = toy;
  SetForcepsInstrument(toy, InstrumentGeometryOf(LaparoscopeInstrument{}));
  // The defaults are the toy grasper's.
  CHECK(toy.opening.jaw_length_mm == Approx(defaults.opening.jaw_length_mm));
  CHECK(toy.tip_refinement.half_width_per_length == Approx(defaults.tip_refinement.half_width_per_length).epsilon(0.01));
  CHECK(toy.tip_refinement.tip_radius_per_length == Approx(defaults.tip_refinement.tip_radius_per_length).epsilon(0.01));
  CHECK(toy.overlap.half_width_per_length == Approx(defaults.overlap.half_width_per_length).epsilon(0.01));
  CHECK(toy.opening.shaft.clevis_jaws == 0.0);

  LaparoscopeInstrument dissector;
  dissector.jaw_length_mm = 16.0;
  dissector.shaft_radius_mm = 2.0;
  dissector.appearance = MarylandDissectorAppearance();
  ForcepsTrackerOptions options;
  options.camera = ForcepsCamera();
  SetForcepsInstrument(options, InstrumentGeometryOf(dissector));
  CHECK(options.Check().empty());
  CHECK(options.instrument.clevis_length_mm == Approx(8.0));
  CHECK(options.opening.jaw_length_mm == Approx(16.0));
  CHECK(options.opening.shaft.shaft_radius_mm == Approx(2.0));
  CHECK(options.opening.shaft.clevis_jaws == Approx(0.5));
  // Tapered jaws: the tip's radius (0.15 of the shaft's) is a third of the mean's at the joint end.
  CHECK(options.tip_refinement.tip_radius_per_length == Approx(0.15 * 2.0 / 16.0));
  CHECK(options.tip_refinement.half_width_per_length == Approx(0.5 * (0.45 + 0.15) * 2.0 / 16.0));

  ForcepsInstrumentGeometry bad;
  bad.jaw_length_mm = 0.5;
  CHECK_THROWS_AS(SetForcepsInstrument(options, bad), std::invalid_argument);
  bad = ForcepsInstrumentGeometry{};
  bad.clevis_length_mm = -1;
  CHECK_FALSE(bad.Check().empty());
}
