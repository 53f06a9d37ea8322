// The instrument annotation XML of the laparoscopic sequence of Sznitman et al. (MICCAI 2012), as in
// ../shared/data/lap-tool-tracking/train.xml:
//   <tagDocument><numberOfFrames>N</numberOfFrames>
//     <frame><PositionIndex> 1175 </PositionIndex><tool> row col scale angle </tool>...</frame> ...
// row, col: image row (y) and column (x) of the instrument head, pixels; scale: head size, pixels;
// angle: shaft direction in radians, atan2(dy, dx) in image axes (y down) of the direction from the
// head towards the handle (checked against the images; only meaningful modulo pi for a shaft).
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace st::server {

struct LapToolAnnotation {
  double row = 0, col = 0;   // head, pixels
  double scale_px = 0;
  double angle_rad = 0;
};

// Frame index (the file name's number) -> the instruments annotated in that frame.
using LapAnnotations = std::map<long long, std::vector<LapToolAnnotation>>;

// Throws std::invalid_argument naming the source and what is malformed (unclosed element, missing
// PositionIndex, a <tool> without four numbers, a duplicate frame, no frames at all).
LapAnnotations ParseLapAnnotations(const std::string& xml, const std::string& source);
LapAnnotations ReadLapAnnotations(const std::filesystem::path& path);

// An annotated sequence folder: DIR/frames/*.png in name order and the one *.xml of DIR. Throws
// std::invalid_argument for a missing frames/ folder, no PNG frame, or not exactly one XML.
struct LapSequence {
  std::vector<std::filesystem::path> frames;
  std::filesystem::path annotations;
};
LapSequence ListLapSequence(const std::filesystem::path& dir);

// A frame's number: the digits of its file name ("001175.png" -> 1175). Throws std::invalid_argument
// when the name has none.
long long LapFrameNumber(const std::filesystem::path& file);

// One estimated instrument head of a frame: position and shaft direction (any sign).
struct LapEstimate {
  double x = 0, y = 0;        // pixels
  double dir_x = 1, dir_y = 0;
};

// The figures of `smart-trocar eval lap-tracking`. Each annotated instrument of a scored frame is matched
// to the nearest estimated head of that frame; an instrument without any estimate is a miss at every
// threshold and counts as an infinite error in the median. mean_px and the angle error (shaft
// directions modulo pi) are over matched instruments only.
struct LapScore {
  int frames = 0, annotations = 0, matched = 0;
  std::vector<std::pair<int, double>> within_px;  // (threshold px, share of annotations)
  double mean_px = 0, median_px = 0, angle_median_deg = 0;
  std::vector<double> errors_px;                 // per annotation, +inf for a miss
  std::vector<double> angle_errors_deg;          // per annotation, NaN for a miss
};

// The score as the eval commands print it: {frames, annotations, within_px{threshold: share}, mean_px,
// median_px, angle_median_deg}.
nlohmann::ordered_json ToJson(const LapScore& score);

// Tracks DIR/frames/*.png in name order with the monocular Frangi tracker (default options; each
// annotation, which marks the instrument's head, is matched to the tracker's head_px, else its tip) and scores
// them against the one *.xml of DIR. debug_dir, when given, receives overlays (estimates green,
// annotations red), errors.csv and per-annotation offsets. fps: tracking only, decoding excluded.
// Throws std::invalid_argument for a missing folder, no frames, not exactly one XML, an unreadable frame.
struct LapEvaluation {
  LapScore score;
  double fps = 0;
};
LapEvaluation EvaluateLapSequence(const std::filesystem::path& dir, const std::vector<int>& thresholds_px,
                                  const std::optional<std::filesystem::path>& debug_dir = std::nullopt);

// estimates: per scored frame, its estimates. Frames absent from `annotations` count in `frames` only.
LapScore ScoreLapTracking(const LapAnnotations& annotations,
                          const std::map<long long, std::vector<LapEstimate>>& estimates,
                          const std::vector<int>& thresholds_px);

}  // namespace st::server
