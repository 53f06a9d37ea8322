// What every simulated camera of the demo shares: the ceiling poster (designed by vision/poster), the
// ceiling scene around it, the standard trocar camera, the rig that mounts it on each trocar, and the
// instrument catalog of the demo's cholecystectomies and skills lab. The world writes these as the files
// a real installation has (poster.json and its PNG, camera.yaml, instruments.json, one rig.json text per
// port), and the vision bridge reads them back from there, so the demo goes through the same loading
// path as a hospital's configuration.
// Thread-safety: a DemoWorld is immutable after construction; its renderer may be used from any thread.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "server/store/store.h"
#include "vision/poster/poster_map.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/instrument_catalog.h"

namespace st::server::demo {

class DemoWorld {
 public:
  // Writes poster.json, the poster PNG, camera.yaml and instruments.json into folder (created). seed: the
  // ceiling's clutter.
  explicit DemoWorld(const std::filesystem::path& folder, std::uint64_t seed = 1);

  // rig.json of a port, as stored in the port's row: the standard camera on the default mount.
  std::string RigJson(const std::string& port) const;
  // The catalog into the store (upsert by code), so that the API and the analysis name the instruments.
  void RegisterInstruments(store::Store& store) const;
  // The catalog entry of a code ("red+blue"); throws std::invalid_argument when the demo has none.
  const vision::CatalogInstrument& instrument(const std::string& code) const;

  const vision::PosterMap& map() const { return map_; }
  const vision::PinholeCamera& camera() const { return camera_; }
  const Eigen::Isometry3d& trocar_from_camera() const { return trocar_from_camera_; }
  const vision::InstrumentCatalog& catalog() const { return catalog_; }
  const vision::TrocarRenderer& renderer() const { return *renderer_; }

 private:
  void WriteFiles(const std::filesystem::path& folder, const cv::Mat& art) const;
  vision::PosterMap map_;
  vision::PinholeCamera camera_;
  Eigen::Isometry3d trocar_from_camera_;
  vision::InstrumentCatalog catalog_;
  std::unique_ptr<vision::TrocarRenderer> renderer_;
};

// The demo's instruments: those of analytics/timeline's cholecystectomy simulator (same codes, names and
// types), a liver retractor for the fourth port, and the two Maryland graspers of the skills lab (two-colour
// codes, so that their roll is read too).
vision::InstrumentCatalog DemoInstrumentCatalog();
// The skills lab's graspers, left and right hand.
inline constexpr const char* kLabLeftCode = "red+green";
inline constexpr const char* kLabRightCode = "blue+yellow";
// The entry of a code in a catalog; throws std::invalid_argument when it has none.
const vision::CatalogInstrument& FindInstrument(const vision::InstrumentCatalog& catalog, const std::string& code);

}  // namespace st::server::demo
