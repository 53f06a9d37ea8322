// Readers of annotated phase tables for `smart-trocar eval phases` and model learning:
//  - Cholec80-style CSV: column ID, then <phase>-S, <phase>-E, <phase>-T per phase as HH:MM:SS:FF at
//    25 fps, NA when the phase is absent; names may be padded; -T and other columns are ignored.
//  - video lengths CSV (first column the ID, a column video_len in frames at 25 fps).
//  - a folder of such tables and ANVIL files (server/io/anvil.h), grouped by procedure ID.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analytics/timeline/phase_annotation.h"

namespace st::server {

// "HH:MM:SS:FF" -> seconds; nullopt for "NA" or empty. Throws std::invalid_argument otherwise bad
// (including FF >= fps). `where` names the field in the message.
std::optional<double> ParseFrameTimestamp(const std::string& text, double fps, const std::string& where);

// One annotation per row, keyed by the row's ID; end_s is the last phase end (the caller may replace it
// with the video length). Throws naming file, line and column.
std::vector<std::pair<std::string, analytics::PhaseAnnotation>> ReadPhaseTable(const std::filesystem::path& path,
                                                                             double fps = 25.0);
// ID -> length in seconds.
std::map<std::string, double> ReadVideoLengths(const std::filesystem::path& path, double fps = 25.0);

// Every phase table (*.csv whose header starts with ID and has -S/-E columns) and ANVIL file (*.anvil)
// under dir, grouped by procedure ID in ID order. With lengths, a procedure's end is its video length
// (when the video runs past the last annotated phase, the remainder is time still in the procedure: the
// last instrument comes out when the video ends); without, the end of its last phase.
// Throws when dir holds no annotation, or a length is shorter than an annotated phase.
std::vector<analytics::AnnotatedProcedure> LoadPhaseData(const std::filesystem::path& dir,
                                                         const std::map<std::string, double>* lengths_s = nullptr);

}  // namespace st::server
