// The default poster on a cluttered ceiling seen by the standard trocar camera, built once per test run.
#pragma once
#include <memory>

#include "vision/poster/poster_design.h"
#include "vision/rig/rig.h"
#include "vision/render/standard_conditions.h"
#include "vision/render/trocar_renderer.h"

namespace st::testing {

struct StandardCeiling {
  vision::PosterMap map;
  std::shared_ptr<const vision::CeilingScene> scene;
  vision::PinholeCamera camera;
  std::unique_ptr<vision::TrocarRenderer> renderer;
};

inline const StandardCeiling& Ceiling() {
  static const StandardCeiling ceiling = [] {
    StandardCeiling s;
    s.map = vision::DesignPoster(vision::PosterDesignOptions{});
    s.scene = std::make_shared<vision::CeilingScene>(s.map, vision::RenderPosterArt(s.map), vision::CeilingClutterOptions{});
    s.camera = vision::StandardTrocarCamera();
    s.renderer = std::make_unique<vision::TrocarRenderer>(s.camera, s.scene);
    return s;
  }();
  return ceiling;
}

}  // namespace st::testing
