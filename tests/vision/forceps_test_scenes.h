// Rendered forceps frames shared by the forceps tests: random poses (RandomForcepsFrame) of an instrument
// drawn with a given appearance, with their truth.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "vision/forceps/forceps_scenes.h"

namespace st::vision::testing {

struct RenderedForceps {
  LaparoscopeFrame frame;
  ForcepsTruth truth;
};

inline std::vector<RenderedForceps> RandomForcepsFrames(std::uint64_t tissue, std::uint64_t seed, int n, const InstrumentAppearance& look) {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(tissue));
  std::mt19937_64 rng(seed);
  std::vector<RenderedForceps> out;
  for (int k = 0; k < n; ++k) {
    LaparoscopeFrameSpec spec = RandomForcepsFrame(rng, camera);
    spec.instruments.front().appearance = look;
    out.push_back({renderer.Render(spec), ComputeForcepsTruth(camera, spec.scene_from_camera, spec.instruments.front())});
  }
  return out;
}

}  // namespace st::vision::testing
