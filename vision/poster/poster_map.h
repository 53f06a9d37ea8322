// The poster map (DESIGN.md "File formats", poster.json): which crosses are printed where, their colour
// code and the feature points each one yields, in room millimetres. The PNG and this map are the contract
// between the poster designer, the renderer and the cross detector.
//
// Cross geometry, in the cross's own frame (origin at its centre, arm 0 along +x' = orientation, arms
// numbered counter-clockwise as seen on the printed face, i.e. in room x-right / y-up):
//   a = size_mm / 2 (centre to arm end), w = arm_width_mm / 2, t = outline_mm.
//   Silhouette (dark, kOutline colour): the union of the bars |x'| <= a, |y'| <= w and |x'| <= w, |y'| <= a.
//   Centre square |x'|, |y'| <= w - t: white. Arm k's colour patch: along the arm from w to a - t,
//   across it |.| <= w - t, in palette colour arm_colours[k]. What remains of the silhouette is the dark
//   outline (t wide), including a t-wide line separating each arm patch from the centre square.
// Feature points (all on the silhouette's outer boundary, dark against the white poster), in this order:
//   0 "centre"                 the cross centre (intersection of the arm axes)
//   1..4 "arm{k}_end"          middle of arm k's end edge, c + a d_k (the points of the Smart Trocar thesis)
//   5..12 "arm{k}_end_ccw", "arm{k}_end_cw"  the two corners of arm k's end, c + a d_k +- w n_k
//   13..16 "corner{k}"         the concave corner between arm k and arm k+1, c + w d_k + w n_k
// with d_k the unit direction of arm k and n_k = d_{k+1} its counter-clockwise normal.
//
// Code: arm_colours read counter-clockwise from arm 0. The designer uses four distinct colours, so a
// code is a rotation-free necklace: whichever arm a camera sees first, the colours name the cross and
// which arm is arm 0 (see poster_design.h).
//
// Thread-safety: plain values; const use from several threads is safe.
#pragma once
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace st::vision {

inline constexpr int kCrossFeatureCount = 17;

struct CrossFeature {
  std::string name;           // "centre", "arm0_end", ... as above
  Eigen::Vector3d p_in_room;  // mm, z = 0 on the printed face
};

struct PosterCross {
  int id = -1;
  std::array<int, 4> arm_colours{};  // palette indices, counter-clockwise from arm 0
  Eigen::Vector2d centre_mm = Eigen::Vector2d::Zero();
  double size_mm = 140.0;       // arm end to arm end
  double arm_width_mm = 44.0;   // across an arm
  double outline_mm = 6.0;      // dark outline and separator width
  double orientation_rad = 0.0; // direction of arm 0 from room +x, counter-clockwise
  std::vector<CrossFeature> features;  // kCrossFeatureCount points in the order above

  // Empty when the geometry is consistent (positive sizes, outline thinner than half an arm, colours in
  // the palette, features equal to CrossFeaturePoints within 1e-6 mm), else what is wrong.
  std::string Check() const;
};

// The feature points implied by a cross's geometry, in the documented order.
std::vector<CrossFeature> CrossFeaturePoints(const PosterCross& cross);

// What a point of the printed face looks like, from the cross geometry above.
enum class CrossRegion { kOutside, kOutline, kCentre, kArm0, kArm1, kArm2, kArm3 };
CrossRegion CrossRegionAt(const PosterCross& cross, const Eigen::Vector2d& p_mm);

struct PosterMap {
  std::string png = "poster.png";  // art file name, beside the map
  // Room position of the centre of PNG pixel (0, 0); pixel (u, v) is at (x + u mm_per_px, y - v mm_per_px).
  Eigen::Vector2d png_top_left_mm = Eigen::Vector2d::Zero();
  double mm_per_px = 0.25;
  int png_width_px = 0, png_height_px = 0;
  // The printed area: x in [area_min_mm.x, area_max_mm.x], y likewise (room mm).
  Eigen::Vector2d area_min_mm = Eigen::Vector2d::Zero(), area_max_mm = Eigen::Vector2d::Zero();
  std::vector<PosterCross> crosses;

  // Empty when usable (ids unique and 0..n-1 in order, every cross valid and inside the area, PNG size
  // positive), else what is wrong, naming the cross.
  std::string Check() const;
  // The cross of an id; throws std::invalid_argument for an unknown id.
  const PosterCross& cross(int id) const;
  // Room position (mm) of the centre of PNG pixel (u, v), and back.
  Eigen::Vector2d PixelToRoom(double u, double v) const;
  Eigen::Vector2d RoomToPixel(const Eigen::Vector2d& p_mm) const;
};

// Reads poster.json; throws std::invalid_argument naming the file and the bad field (or what Check said).
PosterMap LoadPosterMap(const std::filesystem::path& path);
// Writes poster.json (indented) through a temporary file and a rename.
void SavePosterMap(const PosterMap& map, const std::filesystem::path& path);
std::string PosterMapToJson(const PosterMap& map);
PosterMap PosterMapFromJson(const std::string& text, const std::string& what = "poster map");

}  // namespace st::vision
