#include "vision/rig/instrument_catalog.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "vision/poster/palette.h"
#include "vision/rig/text_file.h"

namespace st::vision {
namespace {
constexpr std::array<const char*, 11> kTypes{"grasper", "scissors", "hook", "clip_applier", "needle_holder", "irrigator",
                                             "bipolar", "specimen_bag", "retractor", "laparoscope", "other"};
}

std::string CatalogInstrument::code_text() const { return PaletteName(colour0) + "+" + PaletteName(colour1); }

std::optional<CatalogInstrument> InstrumentCatalog::find(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (const auto& i : instruments)
    if (i.colour0 == a && i.colour1 == b) return i;
  return std::nullopt;
}

InstrumentCatalog InstrumentCatalogFromJson(const std::string& text, const std::string& what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(what + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("instruments") || !j["instruments"].is_array())
    throw std::invalid_argument(what + ": field 'instruments' must be an array");
  InstrumentCatalog catalog;
  for (size_t n = 0; n < j["instruments"].size(); ++n) {
    const auto& e = j["instruments"][n];
    const std::string where = what + ": instruments[" + std::to_string(n) + "]";
    auto number = [&](const char* field) {
      if (!e.contains(field) || !e[field].is_number()) throw std::invalid_argument(where + ": field '" + field + "' must be a number");
      const double v = e[field].get<double>();
      if (!(v > 0)) throw std::invalid_argument(where + ": field '" + field + "' must be positive");
      return v;
    };
    CatalogInstrument i;
    if (!e.contains("code") || !e["code"].is_array() || e["code"].size() != 2 || !e["code"][0].is_string() || !e["code"][1].is_string())
      throw std::invalid_argument(where + ": field 'code' must be two palette colour names");
    const auto a = PaletteIndex(e["code"][0].get<std::string>()), b = PaletteIndex(e["code"][1].get<std::string>());
    if (!a || !b) throw std::invalid_argument(where + ": field 'code' has a colour outside the palette");
    i.colour0 = std::min(*a, *b);
    i.colour1 = std::max(*a, *b);
    if (!e.contains("name") || !e["name"].is_string()) throw std::invalid_argument(where + ": field 'name' must be a string");
    i.name = e["name"].get<std::string>();
    i.type = e.contains("type") && e["type"].is_string() ? e["type"].get<std::string>() : "";
    if (std::find(kTypes.begin(), kTypes.end(), i.type) == kTypes.end()) throw std::invalid_argument(where + ": field 'type' is not a known instrument type");
    i.marker_radius_mm = number("marker_radius_mm");
    i.marker_to_tip_mm = number("marker_to_tip_mm");
    i.shaft_diameter_mm = number("shaft_diameter_mm");
    if (catalog.find(i.colour0, i.colour1)) throw std::invalid_argument(where + ": code " + i.code_text() + " is listed twice");
    catalog.instruments.push_back(i);
  }
  return catalog;
}

InstrumentCatalog LoadInstrumentCatalog(const std::filesystem::path& path) {
  return InstrumentCatalogFromJson(ReadTextFile(path, "instrument catalog"), "instrument catalog " + path.string());
}

InstrumentCatalog DefaultInstrumentCatalog() {
  InstrumentCatalog c;
  int n = 0;
  for (int a = 0; a < kPaletteSize; ++a)
    for (int b = a; b < kPaletteSize; ++b, ++n) {
      CatalogInstrument i;
      i.colour0 = a;
      i.colour1 = b;
      i.type = kTypes[static_cast<size_t>(n) % 9];
      i.name = std::string(i.type) + " " + std::to_string(n + 1);
      i.marker_radius_mm = 15.0 + 10.0 * (n % 5) / 4.0;
      i.marker_to_tip_mm = 330.0 + 10.0 * (n % 4);
      i.shaft_diameter_mm = n % 3 == 0 ? 10.0 : 5.0;
      c.instruments.push_back(i);
    }
  return c;
}

}  // namespace st::vision
