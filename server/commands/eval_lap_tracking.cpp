// smart-trocar eval lap-tracking: the monocular Frangi tracker on a real annotated laparoscopic
// sequence (DIR/frames/*.png and one annotation XML in DIR, the format of server/io/lap_annotations.h).
// Frames are tracked in name order as one video; each frame's number is the digits of its file name.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>


#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/lap_annotations.h"

namespace {

namespace fs = std::filesystem;

int EvalLapTracking(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval lap-tracking --data DIR [--debug-dir OUT]",
                     "Tracks DIR/frames/*.png in name order with the monocular Frangi tracker and scores the "
                     "instrument heads against the annotation XML in DIR (<tool> row col scale angle </tool>). "
                     "Every annotated instrument of a present frame counts, matched to the nearest estimated "
                     "head; one without an estimate is a miss at every threshold and an infinite error in "
                     "median_px; mean_px and angle_median_deg (shaft direction modulo 180 degrees) are over "
                     "matched instruments. fps is the tracker's rate on one thread, image decoding excluded. "
                     "Prints JSON {frames, annotations, within_px{10..50}, mean_px, median_px, "
                     "angle_median_deg, fps}.");
  args.option("data", "DIR", "folder with frames/*.png and one annotation .xml", std::nullopt, true)
      .option("debug-dir", "OUT", "write each frame with estimates (green) and annotations (red) as PNG");
  args.parse(argv);
  const auto debug = args.get_optional("debug-dir");
  const std::vector<int> thresholds{10, 20, 30, 40, 50};
  const st::server::LapEvaluation evaluation = st::server::EvaluateLapSequence(
      args.get("data"), thresholds, debug ? std::optional<fs::path>(*debug) : std::nullopt);
  const st::server::LapScore& score = evaluation.score;
  nlohmann::ordered_json out = st::server::ToJson(score);
  out["fps"] = evaluation.fps;
  std::cout << out.dump() << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalLapTracking("eval", "lap-tracking",
                                                "Frangi instrument tracking on an annotated laparoscopic sequence",
                                                EvalLapTracking);

}  // namespace
