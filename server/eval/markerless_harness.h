// Measures the markerless mode (vision/trocar/markerless_rotation.h) on rendered pivoting under the
// standard noise: the rotation relative to the first frame against the renderer's truth, over sequences
// of the trocar turning about its incision as a task moves it. Used by `eval trocar`.
// Thread-safety: a free function; renders and tracks on the calling thread only.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>

namespace st::server {

struct MarkerlessHarnessOptions {
  int sequences = 3;
  double seconds = 60;  // per sequence
  double fps = 30;
  std::uint64_t seed = 1;
};

// JSON: per sequence and over all, the largest and the final rotation error (drift), the share of frames
// with a rotation, the largest rotation from the reference, and the thread CPU time per frame.
nlohmann::json RunMarkerlessHarness(const MarkerlessHarnessOptions& options);

}  // namespace st::server
