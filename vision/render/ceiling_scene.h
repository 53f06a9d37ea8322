// The operating-room ceiling as a camera looking up sees it: the poster (sampled from its PNG and map) on
// a ceiling of acoustic tiles with lamps and air vents around it.
// Thread-safety: immutable after construction; share one scene between renderers and threads.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/poster/poster_map.h"
#include "vision/render/planar_texture.h"

namespace st::vision {

struct CeilingClutterOptions {
  // Side of the square ceiling texture around the room origin, mm: covers the view of a camera 1.7 m
  // below tilted 20 degrees (about 2.4 m x 1.8 m plus the tilt's reach).
  double extent_mm = 7000.0;
  // Ceiling texel, mm. Tiles and lamps have no fine detail; 8 mm keeps the texture at 2.3 MB, in cache.
  double mm_per_texel = 8.0;
  double tile_mm = 600.0;  // suspended-ceiling grid pitch
  int lamps = 6;           // surgical-room panel lights, placed off the poster
  int vents = 4;           // air vents with slats
  bool clutter = true;     // false: a plain off-white ceiling (chessboard tests)
  std::uint64_t seed = 1;
  std::string Check() const;
};

class CeilingScene {
 public:
  // The poster at its map's placement, with clutter around it.
  CeilingScene(const PosterMap& map, const cv::Mat& art, const CeilingClutterOptions& options);
  // Any planar texture (a chessboard, say) on a ceiling, without a poster map.
  CeilingScene(PlanarTexture texture, const CeilingClutterOptions& options);

  const PlanarTexture& poster() const { return poster_; }
  const PlanarTexture& ceiling() const { return ceiling_; }
  bool has_map() const { return has_map_; }
  const PosterMap& map() const { return map_; }  // empty crosses when !has_map()

 private:
  void BuildCeiling(const CeilingClutterOptions& options);
  PlanarTexture poster_, ceiling_;
  PosterMap map_;
  bool has_map_ = false;
};

}  // namespace st::vision
