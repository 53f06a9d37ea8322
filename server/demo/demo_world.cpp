#include "server/demo/demo_world.h"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vision/poster/palette.h"
#include "vision/poster/poster_design.h"
#include "vision/rig/rig.h"

namespace st::server::demo {

namespace {

vision::CatalogInstrument Entry(const std::string& c0, const std::string& c1, const std::string& name,
                                const std::string& type, double radius_mm, double shaft_mm) {
  vision::CatalogInstrument i;
  i.colour0 = *vision::PaletteIndex(c0);
  i.colour1 = *vision::PaletteIndex(c1);
  if (i.colour0 > i.colour1) std::swap(i.colour0, i.colour1);
  i.name = name;
  i.type = type;
  i.marker_radius_mm = radius_mm;
  i.marker_to_tip_mm = 360.0;
  i.shaft_diameter_mm = shaft_mm;
  return i;
}

}  // namespace

vision::InstrumentCatalog DemoInstrumentCatalog() {
  vision::InstrumentCatalog c;
  // Codes, names and types as analytics/timeline/cholecystectomy_simulator.cpp uses them.
  c.instruments = {Entry("red", "red", "Atraumatic grasper", "grasper", 20, 5),
                   Entry("blue", "blue", "L-hook", "hook", 18, 5),
                   Entry("green", "green", "Clip applier", "clip_applier", 20, 10),
                   Entry("yellow", "yellow", "Scissors", "scissors", 18, 5),
                   Entry("cyan", "cyan", "Suction irrigator", "irrigator", 18, 5),
                   Entry("magenta", "magenta", "Bipolar forceps", "bipolar", 18, 5),
                   Entry("red", "blue", "Specimen bag", "specimen_bag", 20, 10),
                   Entry("green", "yellow", "Liver retractor", "retractor", 22, 10),
                   Entry("red", "green", "Maryland grasper (left)", "grasper", 20, 5),
                   Entry("blue", "yellow", "Maryland grasper (right)", "grasper", 20, 5)};
  return c;
}

// The poster at the printable 4 px/mm of the standard conditions: at 2 px/mm the corners the trackers
// refine lose accuracy (position p95 4.3 mm instead of 1.7 mm in the demo's test).
DemoWorld::DemoWorld(const std::filesystem::path& folder, std::uint64_t seed)
    : map_(vision::DesignPoster(vision::PosterDesignOptions{})),
      camera_(vision::StandardTrocarCamera()),
      trocar_from_camera_(vision::DefaultTrocarFromCamera()),
      catalog_(DemoInstrumentCatalog()) {
  // The art is only needed to write it and to build the scene's texture pyramid; it is not kept.
  const cv::Mat art = vision::RenderPosterArt(map_);
  WriteFiles(folder, art);
  vision::CeilingClutterOptions clutter;
  clutter.seed = seed;
  renderer_ = std::make_unique<vision::TrocarRenderer>(camera_, std::make_shared<vision::CeilingScene>(map_, art, clutter));
}

void DemoWorld::WriteFiles(const std::filesystem::path& folder, const cv::Mat& art) const {
  std::filesystem::create_directories(folder);
  vision::SavePosterMap(map_, folder / "poster.json");
  if (!cv::imwrite((folder / map_.png).string(), art)) throw std::runtime_error("cannot write " + (folder / map_.png).string());
  vision::SaveCamera(camera_, folder / "camera.yaml");
  nlohmann::json j;
  j["instruments"] = nlohmann::json::array();
  for (const auto& i : catalog_.instruments)
    j["instruments"].push_back({{"code", {vision::PaletteName(i.colour0), vision::PaletteName(i.colour1)}},
                                {"name", i.name},
                                {"type", i.type},
                                {"marker_radius_mm", i.marker_radius_mm},
                                {"marker_to_tip_mm", i.marker_to_tip_mm},
                                {"shaft_diameter_mm", i.shaft_diameter_mm}});
  std::ofstream out(folder / "instruments.json");
  out << j.dump(2) << "\n";
  if (!out.flush()) throw std::runtime_error("cannot write " + (folder / "instruments.json").string());
}

std::string DemoWorld::RigJson(const std::string& port) const {
  const Eigen::Quaterniond q(trocar_from_camera_.linear());
  const Eigen::Vector3d p = trocar_from_camera_.translation();
  return nlohmann::json{{"port", port},
                        {"camera", "camera.yaml"},
                        {"trocar_from_camera",
                         {{"position_mm", {p.x(), p.y(), p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}}}
      .dump();
}

void DemoWorld::RegisterInstruments(store::Store& store) const {
  for (const auto& i : catalog_.instruments) {
    store::Instrument row;
    row.code = i.code_text();
    row.name = i.name;
    row.type = i.type;
    row.marker_radius_mm = i.marker_radius_mm;
    row.marker_to_tip_mm = i.marker_to_tip_mm;
    row.shaft_diameter_mm = i.shaft_diameter_mm;
    store.upsert_instrument(row);
  }
}

const vision::CatalogInstrument& FindInstrument(const vision::InstrumentCatalog& catalog, const std::string& code) {
  for (const auto& i : catalog.instruments)
    if (i.code_text() == code) return i;
  throw std::invalid_argument("the demo catalog has no instrument '" + code + "'");
}

const vision::CatalogInstrument& DemoWorld::instrument(const std::string& code) const { return FindInstrument(catalog_, code); }

}  // namespace st::server::demo
