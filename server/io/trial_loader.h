// Loads one recorded trial as instrument tracks, from the project's tool CSV or JIGSAWS kinematics, so that
// analyze, cohort and score read every supported format the same way.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analytics/trajectory/track.h"

namespace st::server {

enum class TrialFormat { kAuto, kToolCsv, kJigsaws };

// "auto", "tool-csv" or "jigsaws"; throws std::invalid_argument otherwise.
TrialFormat ParseTrialFormat(const std::string& name);

// Auto-detection: a file whose first non-blank line starts with "frame," is a tool CSV, anything else is
// read as JIGSAWS kinematics. Throws std::invalid_argument naming the file and line of bad input.
std::vector<analytics::InstrumentTrack> LoadTrialTracks(const std::filesystem::path& path, TrialFormat format = TrialFormat::kAuto);

}  // namespace st::server
