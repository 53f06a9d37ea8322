// Measures the trocar-pose pipelines on rendered frames of the standard conditions with exact ground
// truth: the cross poster (tracking mode or full detection) and, on the same poses, lighting and
// occluders, an ArUco grid board printed on the same area. Used by `bench trocar` and `eval trocar`.
// Thread-safety: a free function; renders and tracks on the calling thread only.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace st::server {

struct TrocarHarnessOptions {
  int trajectories = 10;
  int frames = 300;  // per trajectory, at 30 Hz
  std::uint64_t seed = 1;
  bool aruco = true;          // also run the ArUco baseline on the same frames
  bool tracking_mode = true;  // the cross pipeline's tracking mode (else full detection every frame)
  // Cover all but two crosses of every frame (the published 80 %-obstruction condition); cross only.
  bool obstruct_all_but_two = false;
};

struct PipelineFigures {
  std::string name;
  long long frames = 0, valid = 0, full_detections = 0;
  double rotation_median_deg = 0, rotation_p95_deg = 0, rotation_max_deg = 0;
  double position_median_mm = 0, position_p95_mm = 0;
  double time_median_ms = 0, time_p95_ms = 0;  // thread CPU time of tracking alone, per frame
  nlohmann::json ToJson() const;
};

struct TrocarHarnessResult {
  PipelineFigures cross;
  std::optional<PipelineFigures> aruco;
  nlohmann::json ToJson() const;  // both, with time and accuracy ratios
};

TrocarHarnessResult RunTrocarHarness(const TrocarHarnessOptions& options);

}  // namespace st::server
