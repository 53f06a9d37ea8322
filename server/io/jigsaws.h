// JIGSAWS (Gao et al., M2CAI 2014) kinematics and meta files.
// Kinematics: one line per frame at 30 Hz, 76 whitespace-separated numbers: MTM left 1-19, MTM right 20-38,
// PSM1 39-57, PSM2 58-76; per arm tip xyz (m), rotation r11..r33 row-major, linear velocity xyz, angular
// velocity xyz, gripper angle (rad). The two patient-side arms become two instrument tracks, "PSM1" and
// "PSM2", tip in mm, axis = the tool frame's z axis (third column of the rotation), times k / 30 s.
// Meta: "trial <tab> <tab> level <tab> GRS <tab> <tab> six GRS items", CRLF; level N, I or E.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "analytics/trajectory/track.h"

namespace st::server {

inline constexpr double kJigsawsRateHz = 30.0;

// Throws std::invalid_argument naming the source and line of the first problem (empty file, wrong column
// count, a value that is not a finite number).
std::vector<analytics::InstrumentTrack> ReadJigsawsKinematics(std::istream& in, const std::string& source);
std::vector<analytics::InstrumentTrack> ReadJigsawsKinematics(const std::filesystem::path& path);

struct JigsawsMetaRow {
  std::string trial;      // e.g. "Suturing_B001"
  std::string level;      // "N", "I" or "E"
  int grs_total = 0;
  std::vector<int> grs_items;  // six items
};

// Throws std::invalid_argument naming the line of a malformed row (fewer than 3 fields, a bad level, a
// non-integer score). Blank lines are skipped.
std::vector<JigsawsMetaRow> ReadJigsawsMeta(std::istream& in, const std::string& source);
std::vector<JigsawsMetaRow> ReadJigsawsMeta(const std::filesystem::path& path);

struct JigsawsTrialName {
  std::string task;    // "Suturing"
  std::string user;    // "B"
  int supertrial = 0;  // 1 for "B001"
};
// Parses "Task_Unnn" (e.g. "Knot_Tying_C003"); nullopt when the name does not have that shape.
std::optional<JigsawsTrialName> ParseJigsawsTrialName(const std::string& trial);

}  // namespace st::server
