// The instrument catalog (DESIGN.md "File formats", instruments.json): disc code -> name, type and the
// lengths that turn a disc observation into a tip position.
// Thread-safety: an InstrumentCatalog is immutable after loading; const use from several threads is safe.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace st::vision {

struct CatalogInstrument {
  int colour0 = 0, colour1 = 0;  // palette indices, colour0 <= colour1 (a unicolour code repeats its colour)
  std::string name;
  std::string type;  // grasper, scissors, hook, clip_applier, needle_holder, irrigator, bipolar, specimen_bag, retractor, laparoscope, other
  double marker_radius_mm = 20.0;
  double marker_to_tip_mm = 360.0;
  double shaft_diameter_mm = 5.0;
  // "red+blue" as in the tool CSV.
  std::string code_text() const;
};

struct InstrumentCatalog {
  std::vector<CatalogInstrument> instruments;
  // The instrument of a code (order of the two colours does not matter), or nullopt.
  std::optional<CatalogInstrument> find(int colour_a, int colour_b) const;
};

// Throws std::invalid_argument naming the file, the entry and the field (unknown colour or type, a code
// listed twice, non-positive lengths).
InstrumentCatalog LoadInstrumentCatalog(const std::filesystem::path& path);
InstrumentCatalog InstrumentCatalogFromJson(const std::string& text, const std::string& what = "instrument catalog");
// A catalog with all 21 codes, for simulation and tests: sizes spread over radius 15-25 mm.
InstrumentCatalog DefaultInstrumentCatalog();

}  // namespace st::vision
