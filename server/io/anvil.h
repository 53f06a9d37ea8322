// Reader of ANVIL annotation XML as in POEM (../shared/data/phases/poem): <video src="ID.mp4">, and a
// track of <el start="s" end="s"> elements each with <attribute name="step">phase</attribute>.
// A small scanner, not a general XML parser: it reads exactly these elements and attributes.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <string>
#include <utility>

#include "analytics/timeline/phase_annotation.h"

namespace st::server {

// Returns (procedure ID, annotation). The ID is the video's file stem, else the file stem before its
// last '_' (ID_01.anvil). Throws std::invalid_argument naming the file for missing or bad attributes.
std::pair<std::string, analytics::PhaseAnnotation> ParseAnvil(const std::string& xml, const std::string& source);
std::pair<std::string, analytics::PhaseAnnotation> ReadAnvil(const std::filesystem::path& path);

}  // namespace st::server
