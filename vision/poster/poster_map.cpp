#include "vision/poster/poster_map.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "vision/poster/palette.h"
#include "vision/rig/text_file.h"

namespace st::vision {
namespace {

using nlohmann::json;

Eigen::Vector2d Direction(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }

std::string CrossLabel(const PosterCross& c) { return "cross " + std::to_string(c.id); }

}  // namespace

std::vector<CrossFeature> CrossFeaturePoints(const PosterCross& cross) {
  const double a = 0.5 * cross.size_mm, w = 0.5 * cross.arm_width_mm;
  std::vector<CrossFeature> out;
  out.reserve(kCrossFeatureCount);
  auto add = [&](std::string name, const Eigen::Vector2d& p) {
    out.push_back({std::move(name), Eigen::Vector3d(p.x(), p.y(), 0.0)});
  };
  const Eigen::Vector2d c = cross.centre_mm;
  add("centre", c);
  for (int k = 0; k < 4; ++k) add("arm" + std::to_string(k) + "_end", c + a * Direction(cross.orientation_rad + k * M_PI_2));
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = Direction(cross.orientation_rad + k * M_PI_2), n = Direction(cross.orientation_rad + (k + 1) * M_PI_2);
    add("arm" + std::to_string(k) + "_end_ccw", c + a * d + w * n);
    add("arm" + std::to_string(k) + "_end_cw", c + a * d - w * n);
  }
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = Direction(cross.orientation_rad + k * M_PI_2), n = Direction(cross.orientation_rad + (k + 1) * M_PI_2);
    add("corner" + std::to_string(k), c + w * d + w * n);
  }
  return out;
}

CrossRegion CrossRegionAt(const PosterCross& cross, const Eigen::Vector2d& p_mm) {
  const Eigen::Vector2d q = p_mm - cross.centre_mm;
  const double cs = std::cos(cross.orientation_rad), sn = std::sin(cross.orientation_rad);
  const double x = cs * q.x() + sn * q.y(), y = -sn * q.x() + cs * q.y();  // in the cross frame
  const double a = 0.5 * cross.size_mm, w = 0.5 * cross.arm_width_mm, t = cross.outline_mm;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool in_h = ax <= a && ay <= w, in_v = ax <= w && ay <= a;
  if (!in_h && !in_v) return CrossRegion::kOutside;
  const double inner = w - t;
  if (ax <= inner && ay <= inner) return CrossRegion::kCentre;
  // Along-arm coordinate s and across-arm coordinate r for the arm this point lies on.
  int arm;
  double s, r;
  if (ax >= ay) {
    arm = x > 0 ? 0 : 2;
    s = ax;
    r = ay;
  } else {
    arm = y > 0 ? 1 : 3;
    s = ay;
    r = ax;
  }
  if (s >= w && s <= a - t && r <= inner) return static_cast<CrossRegion>(static_cast<int>(CrossRegion::kArm0) + arm);
  return CrossRegion::kOutline;
}

std::string PosterCross::Check() const {
  const std::string who = CrossLabel(*this);
  if (!(size_mm > 0) || !std::isfinite(size_mm)) return who + ": size_mm must be positive";
  if (!(arm_width_mm > 0) || arm_width_mm >= size_mm) return who + ": arm_width_mm must be in (0, size_mm)";
  if (!(outline_mm > 0) || outline_mm >= 0.5 * arm_width_mm) return who + ": outline_mm must be in (0, arm_width_mm / 2)";
  if (0.5 * size_mm - outline_mm <= 0.5 * arm_width_mm) return who + ": arms too short for their outline";
  if (!centre_mm.allFinite() || !std::isfinite(orientation_rad)) return who + ": non-finite centre or orientation";
  for (int c : arm_colours)
    if (c < 0 || c >= kPaletteSize) return who + ": arm colour index " + std::to_string(c) + " is not in the palette";
  const auto expected = CrossFeaturePoints(*this);
  if (features.size() != expected.size())
    return who + ": has " + std::to_string(features.size()) + " feature points, expected " + std::to_string(expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    if (features[i].name != expected[i].name)
      return who + ": feature " + std::to_string(i) + " is '" + features[i].name + "', expected '" + expected[i].name + "'";
    if ((features[i].p_in_room - expected[i].p_in_room).norm() > 1e-6)
      return who + ": feature '" + features[i].name + "' does not match the cross geometry";
  }
  return "";
}

std::string PosterMap::Check() const {
  if (!(mm_per_px > 0) || !std::isfinite(mm_per_px)) return "mm_per_px must be positive";
  if (png_width_px <= 0 || png_height_px <= 0) return "png_size_px must be positive";
  if (png.empty()) return "png (the art's file name) is empty";
  if (!(area_max_mm.x() > area_min_mm.x() && area_max_mm.y() > area_min_mm.y())) return "area_mm is empty";
  for (size_t i = 0; i < crosses.size(); ++i) {
    const auto& c = crosses[i];
    if (c.id != static_cast<int>(i)) return "cross ids must be 0..n-1 in order; entry " + std::to_string(i) + " has id " + std::to_string(c.id);
    if (auto e = c.Check(); !e.empty()) return e;
    bool inside = true;  // the silhouette's vertices are all feature points
    for (const auto& f : c.features)
      inside = inside && f.p_in_room.x() >= area_min_mm.x() && f.p_in_room.x() <= area_max_mm.x() &&
               f.p_in_room.y() >= area_min_mm.y() && f.p_in_room.y() <= area_max_mm.y();
    if (!inside)
      return CrossLabel(c) + ": reaches outside the printed area";
  }
  return "";
}

const PosterCross& PosterMap::cross(int id) const {
  if (id < 0 || id >= static_cast<int>(crosses.size())) throw std::invalid_argument("no cross with id " + std::to_string(id));
  return crosses[static_cast<size_t>(id)];
}

Eigen::Vector2d PosterMap::PixelToRoom(double u, double v) const {
  return {png_top_left_mm.x() + u * mm_per_px, png_top_left_mm.y() - v * mm_per_px};
}

Eigen::Vector2d PosterMap::RoomToPixel(const Eigen::Vector2d& p_mm) const {
  return {(p_mm.x() - png_top_left_mm.x()) / mm_per_px, (png_top_left_mm.y() - p_mm.y()) / mm_per_px};
}

std::string PosterMapToJson(const PosterMap& map) {
  json j;
  j["units"] = "mm";
  j["png"] = map.png;
  j["png_top_left_mm"] = {map.png_top_left_mm.x(), map.png_top_left_mm.y()};
  j["png_top_left_note"] = "room position of the centre of PNG pixel (0,0); pixel (u,v) centre at (x + u*mm_per_px, y - v*mm_per_px, 0)";
  j["mm_per_px"] = map.mm_per_px;
  j["png_size_px"] = {map.png_width_px, map.png_height_px};
  j["area_min_mm"] = {map.area_min_mm.x(), map.area_min_mm.y()};
  j["area_max_mm"] = {map.area_max_mm.x(), map.area_max_mm.y()};
  json palette = json::array();
  for (int i = 0; i < kPaletteSize; ++i) {
    const auto& e = PaletteAt(i);
    palette.push_back({{"name", e.name}, {"rgb", {e.rgb[0], e.rgb[1], e.rgb[2]}}});
  }
  j["palette"] = palette;
  j["cross_design"] = {
      {"arm_order", "arm k points at orientation + k*90 deg, counter-clockwise on the printed face (room x right, y up)"},
      {"colours", "arm colours counter-clockwise from arm 0; four distinct colours, a rotation-free code"},
      {"outline_rgb", {25, 25, 25}},
      {"features", "centre, arm{k}_end (arm end middle), arm{k}_end_ccw/_cw (arm end corners), corner{k} (concave, between arm k and k+1); all on the dark silhouette's outer boundary"}};
  json crosses = json::array();
  for (const auto& c : map.crosses) {
    json jc;
    jc["id"] = c.id;
    json colours = json::array();
    for (int k : c.arm_colours) colours.push_back(PaletteName(k));
    jc["colours"] = colours;
    jc["centre_mm"] = {c.centre_mm.x(), c.centre_mm.y()};
    jc["size_mm"] = c.size_mm;
    jc["arm_width_mm"] = c.arm_width_mm;
    jc["outline_mm"] = c.outline_mm;
    jc["orientation_deg"] = c.orientation_rad * 180.0 / M_PI;
    json features = json::array();
    for (const auto& f : c.features)
      features.push_back({{"name", f.name}, {"p_mm", {f.p_in_room.x(), f.p_in_room.y(), f.p_in_room.z()}}});
    jc["features"] = features;
    crosses.push_back(jc);
  }
  j["crosses"] = crosses;
  return j.dump(1);
}

PosterMap PosterMapFromJson(const std::string& text, const std::string& what) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(what + ": not valid JSON: " + e.what());
  }
  auto fail = [&](const std::string& field, const std::string& msg) -> std::invalid_argument {
    return std::invalid_argument("field '" + field + "' " + msg);
  };
  auto get = [&](const json& o, const std::string& field) -> const json& {
    if (!o.is_object() || !o.contains(field)) throw fail(field, "is missing");
    return o.at(field);
  };
  auto number = [&](const json& o, const std::string& field) {
    const json& v = get(o, field);
    if (!v.is_number()) throw fail(field, "must be a number");
    return v.get<double>();
  };
  auto vec2 = [&](const json& o, const std::string& field) {
    const json& v = get(o, field);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) throw fail(field, "must be [x, y]");
    return Eigen::Vector2d(v[0].get<double>(), v[1].get<double>());
  };
  PosterMap map;
  try {
  if (!j.is_object()) throw std::invalid_argument("must be a JSON object");
  if (get(j, "units") != "mm") throw fail("units", "must be \"mm\"");
  if (!get(j, "png").is_string()) throw fail("png", "must be a file name");
  map.png = j["png"].get<std::string>();
  map.png_top_left_mm = vec2(j, "png_top_left_mm");
  map.mm_per_px = number(j, "mm_per_px");
  const Eigen::Vector2d size = vec2(j, "png_size_px");
  map.png_width_px = static_cast<int>(size.x());
  map.png_height_px = static_cast<int>(size.y());
  map.area_min_mm = vec2(j, "area_min_mm");
  map.area_max_mm = vec2(j, "area_max_mm");
  const json& crosses = get(j, "crosses");
  if (!crosses.is_array()) throw fail("crosses", "must be an array");
  for (size_t i = 0; i < crosses.size(); ++i) {
    const json& jc = crosses[i];
    const std::string where = "crosses[" + std::to_string(i) + "].";
    PosterCross c;
    try {
      if (!get(jc, "id").is_number_integer()) throw fail("id", "must be an integer");
      c.id = jc["id"].get<int>();
      const json& colours = get(jc, "colours");
      if (!colours.is_array() || colours.size() != 4) throw fail("colours", "must list four palette colour names");
      for (size_t k = 0; k < 4; ++k) {
        const auto idx = colours[k].is_string() ? PaletteIndex(colours[k].get<std::string>()) : std::nullopt;
        if (!idx) throw fail("colours", "has an entry that is not a palette colour name");
        c.arm_colours[k] = *idx;
      }
      c.centre_mm = vec2(jc, "centre_mm");
      c.size_mm = number(jc, "size_mm");
      c.arm_width_mm = number(jc, "arm_width_mm");
      c.outline_mm = number(jc, "outline_mm");
      c.orientation_rad = number(jc, "orientation_deg") * M_PI / 180.0;
      const json& features = get(jc, "features");
      if (!features.is_array()) throw fail("features", "must be an array");
      for (const json& f : features) {
        const json& p = get(f, "p_mm");
        if (!get(f, "name").is_string() || !p.is_array() || p.size() != 3) throw fail("features", "entries need a name and p_mm [x, y, z]");
        c.features.push_back({f["name"].get<std::string>(), Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>())});
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + e.what());
    } catch (const json::exception& e) {
      throw std::invalid_argument(where + e.what());
    }
    map.crosses.push_back(std::move(c));
  }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  if (auto e = map.Check(); !e.empty()) throw std::invalid_argument(what + ": " + e);
  return map;
}

PosterMap LoadPosterMap(const std::filesystem::path& path) {
  return PosterMapFromJson(ReadTextFile(path, "poster map"), "poster map " + path.string());
}

void SavePosterMap(const PosterMap& map, const std::filesystem::path& path) {
  if (auto e = map.Check(); !e.empty()) throw std::invalid_argument("cannot save an invalid poster map: " + e);
  WriteTextFileAtomic(path, PosterMapToJson(map) + "\n", "poster map");
}

}  // namespace st::vision
