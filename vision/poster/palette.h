// The six-colour palette of DESIGN.md ("Markers"), shared by the ceiling poster's crosses and the
// instruments' disc markers, with the names used in every file format ("red", "green", ...).
// Thread-safety: constants and pure functions only.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

inline constexpr int kPaletteSize = 6;

// Palette index order is the contract order (half 0 of a disc carries the lower index).
enum class PaletteColour : int { kRed = 0, kGreen = 1, kBlue = 2, kYellow = 3, kCyan = 4, kMagenta = 5 };

struct PaletteEntry {
  const char* name;
  std::array<std::uint8_t, 3> rgb;  // sRGB, 0..255
};

inline constexpr std::array<PaletteEntry, kPaletteSize> kPalette{{
    {"red", {220, 40, 40}},
    {"green", {40, 170, 60}},
    {"blue", {40, 80, 220}},
    {"yellow", {240, 210, 40}},
    {"cyan", {40, 200, 220}},
    {"magenta", {210, 50, 200}},
}};

// Throws std::invalid_argument for an index outside 0..5.
const PaletteEntry& PaletteAt(int index);
// OpenCV's BGR order, as cv::Mat images store it.
cv::Vec3b PaletteBgr(int index);
std::string PaletteName(int index);
// The index of a palette name ("red" -> 0), std::nullopt for anything else (case-sensitive).
std::optional<int> PaletteIndex(const std::string& name);

}  // namespace st::vision
