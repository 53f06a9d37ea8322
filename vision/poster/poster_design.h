// Designs the ceiling poster of coloured crosses for a ceiling area, and renders its art (PNG at a stated
// scale, SVG at true scale for a print shop).
//
// The code. Each cross carries four distinct palette colours on its four arms, read counter-clockwise.
// Read from any starting arm the sequence is the same necklace, and because the four colours differ the
// necklace has no rotational symmetry: the colours alone give both the cross's identity and which arm is
// arm 0, whatever the camera's yaw. Of the 90 such necklaces the code book keeps 30 that use every ordered
// triple of distinct colours exactly once (6*5*4 = 120 triples, 4 per code): any three consecutive arms,
// e.g. with the fourth hidden, name the cross and its arm 0, and two codes differ in at least two arms under
// every rotation, so a single misread arm never turns one valid code into another. Codes are assigned to a regular grid of crosses; when a poster
// needs more crosses than there are codes, codes are reused under the neighbourhood rule that no ordered
// pair of codes appears twice at the same relative placement (see poster_identifiability.h), so that any
// two visible crosses still fix the pose.
//
// Thread-safety: free functions on values.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/poster/poster_map.h"

namespace st::vision {

struct PosterDesignOptions {
  // Printed ceiling area, mm. The room origin is the area's centre, x right and y up on the printed face.
  double area_width_mm = 1500.0;
  double area_height_mm = 1200.0;
  // Cross span, arm end to arm end, mm. At 1.7 m with a 640 px, 70 degree camera (f ~ 457 px) 140 mm
  // spans ~38 px and each colour patch ~11 x 8 px, enough to read its hue.
  double cross_size_mm = 140.0;
  // Arm width as a fraction of the span: wide enough for colour patches, narrow enough for sharp corners.
  double arm_width_fraction = 0.31;
  // Dark outline and separator width, mm (~1.6 px at 1.7 m): a strong edge for corner refinement.
  double outline_mm = 6.0;
  // Smallest centre-to-centre pitch as a multiple of the span; more crosses give more points, but
  // closer crosses merge in blurred images.
  double min_pitch_factor = 1.6;
  // Blank margin between the area's border and the nearest arm end, mm.
  double margin_mm = 40.0;
  // Art resolution, pixels per mm (poster --px-per-mm).
  double px_per_mm = 4.0;
  std::string png_name = "poster.png";

  std::string Check() const;
};

using CrossCode = std::array<int, 4>;

// The code book: 30 four-distinct-colour necklaces, each in its lexicographically smallest rotation, that
// together contain every ordered triple of distinct colours (three consecutive arms) exactly once. It was
// found by a randomised greedy packing of triples; tests verify the triple property.
const std::vector<CrossCode>& CrossCodeBook();
// a's arms shifted: result[m] = a[(m + r) % 4].
CrossCode RotateCode(const CrossCode& a, int r);
// Minimum over the four rotations of the number of arms in which a and b differ.
int CyclicCodeDistance(const CrossCode& a, const CrossCode& b);

// Lays out the grid and assigns codes; throws std::invalid_argument when the options are unusable or the
// area cannot hold two crosses.
PosterMap DesignPoster(const PosterDesignOptions& options);

// The art as an 8-bit BGR image of map.png_width_px x map.png_height_px, white background, each pixel the
// area average of the cross regions over it (4 x 4 samples).
cv::Mat RenderPosterArt(const PosterMap& map);

// The same art as an SVG document at true scale (width/height in mm, viewBox in mm).
std::string PosterSvg(const PosterMap& map);

// sRGB of the dark outline (not pure black, as printers deliver).
inline constexpr std::array<unsigned char, 3> kOutlineRgb{25, 25, 25};

}  // namespace st::vision
