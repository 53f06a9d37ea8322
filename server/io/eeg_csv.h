// EEG eSense signals for the attention/meditation similarity (analytics/metrics/attention.h), as CSV:
//   t_s,attention,meditation
// one row per reading, time in seconds since the session start, values 0..100 (NeuroSky eSense).
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <iosfwd>

#include "analytics/metrics/attention.h"

namespace st::server {

// Throws std::invalid_argument naming the line and column of the first problem (header, column count,
// number, value outside 0..100, time not increasing, fewer than 2 rows).
analytics::EegSignals ReadEegCsv(std::istream& in, const std::string& source);
analytics::EegSignals ReadEegCsv(const std::filesystem::path& path);

}  // namespace st::server
