#include "vision/poster/palette.h"

#include <stdexcept>

namespace st::vision {

const PaletteEntry& PaletteAt(int index) {
  if (index < 0 || index >= kPaletteSize)
    throw std::invalid_argument("palette index must be 0.." + std::to_string(kPaletteSize - 1) + ", got " +
                                std::to_string(index));
  return kPalette[static_cast<size_t>(index)];
}

cv::Vec3b PaletteBgr(int index) {
  const auto& rgb = PaletteAt(index).rgb;
  return {rgb[2], rgb[1], rgb[0]};
}

std::string PaletteName(int index) { return PaletteAt(index).name; }

std::optional<int> PaletteIndex(const std::string& name) {
  for (int i = 0; i < kPaletteSize; ++i)
    if (name == kPalette[static_cast<size_t>(i)].name) return i;
  return std::nullopt;
}

}  // namespace st::vision
