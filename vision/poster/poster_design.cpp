#include "vision/poster/poster_design.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "vision/poster/palette.h"
#include "vision/poster/poster_identifiability.h"
#include <algorithm>

namespace st::vision {

std::string PosterDesignOptions::Check() const {
  if (!(area_width_mm > 0) || !(area_height_mm > 0)) return "area must be positive, got " + std::to_string(area_width_mm) + " x " + std::to_string(area_height_mm) + " mm";
  if (area_width_mm > 20000 || area_height_mm > 20000) return "area must be at most 20 x 20 m";
  if (!(cross_size_mm > 10)) return "cross_size_mm must be over 10 mm";
  if (!(arm_width_fraction > 0.1 && arm_width_fraction < 0.6)) return "arm_width_fraction must be in (0.1, 0.6)";
  if (!(outline_mm > 0) || outline_mm >= 0.25 * arm_width_fraction * cross_size_mm) return "outline_mm must be positive and under a quarter of the arm width";
  if (!(min_pitch_factor >= 1.1)) return "min_pitch_factor must be at least 1.1 (crosses must not touch)";
  if (!(margin_mm >= 0)) return "margin_mm must not be negative";
  if (!(px_per_mm > 0 && px_per_mm <= 20)) return "px_per_mm must be in (0, 20], got " + std::to_string(px_per_mm);
  if (area_width_mm * area_height_mm * px_per_mm * px_per_mm > 4e8) return "art would exceed 400 megapixels; lower px_per_mm";
  if (png_name.empty()) return "png_name is empty";
  return "";
}

CrossCode RotateCode(const CrossCode& a, int r) {
  CrossCode out{};
  for (int m = 0; m < 4; ++m) out[static_cast<size_t>(m)] = a[static_cast<size_t>(((m + r) % 4 + 4) % 4)];
  return out;
}

int CyclicCodeDistance(const CrossCode& a, const CrossCode& b) {
  int best = 4;
  for (int r = 0; r < 4; ++r) {
    const CrossCode br = RotateCode(b, r);
    int d = 0;
    for (size_t m = 0; m < 4; ++m) d += a[m] != br[m];
    best = std::min(best, d);
  }
  return best;
}

const std::vector<CrossCode>& CrossCodeBook() {
  // Palette order: 0 red, 1 green, 2 blue, 3 yellow, 4 cyan, 5 magenta.
  static const std::vector<CrossCode> book{
      {0, 1, 2, 4}, {0, 1, 3, 2}, {0, 1, 4, 5}, {0, 1, 5, 3}, {0, 2, 1, 5}, {0, 2, 3, 4}, {0, 2, 4, 3}, {0, 2, 5, 1},
      {0, 3, 1, 2}, {0, 3, 2, 5}, {0, 3, 4, 1}, {0, 3, 5, 4}, {0, 4, 1, 3}, {0, 4, 2, 1}, {0, 4, 3, 5}, {0, 4, 5, 2},
      {0, 5, 1, 4}, {0, 5, 2, 3}, {0, 5, 3, 1}, {0, 5, 4, 2}, {1, 2, 3, 5}, {1, 2, 5, 4}, {1, 3, 4, 5}, {1, 3, 5, 2},
      {1, 4, 2, 3}, {1, 4, 3, 2}, {1, 5, 2, 4}, {1, 5, 4, 3}, {2, 4, 5, 3}, {2, 5, 3, 4}};
  return book;
}

PosterMap DesignPoster(const PosterDesignOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("poster design: " + e);
  const double half = 0.5 * o.cross_size_mm, reach = half + o.margin_mm;
  const double usable_w = o.area_width_mm - 2 * reach, usable_h = o.area_height_mm - 2 * reach;
  const double pitch_min = o.min_pitch_factor * o.cross_size_mm;
  if (usable_w < 0 || usable_h < 0) throw std::invalid_argument("poster design: area too small for one cross with its margin");
  const int cols = static_cast<int>(std::floor(usable_w / pitch_min)) + 1;
  const int rows = static_cast<int>(std::floor(usable_h / pitch_min)) + 1;
  if (cols * rows < 2) throw std::invalid_argument("poster design: the area holds fewer than two crosses; at least two are needed for a pose");
  const double pitch_x = cols > 1 ? usable_w / (cols - 1) : 0.0, pitch_y = rows > 1 ? usable_h / (rows - 1) : 0.0;

  PosterMap map;
  map.png = o.png_name;
  map.mm_per_px = 1.0 / o.px_per_mm;
  map.png_width_px = static_cast<int>(std::lround(o.area_width_mm * o.px_per_mm));
  map.png_height_px = static_cast<int>(std::lround(o.area_height_mm * o.px_per_mm));
  map.area_min_mm = {-0.5 * o.area_width_mm, -0.5 * o.area_height_mm};
  map.area_max_mm = {0.5 * o.area_width_mm, 0.5 * o.area_height_mm};
  map.png_top_left_mm = {map.area_min_mm.x() + 0.5 * map.mm_per_px, map.area_max_mm.y() - 0.5 * map.mm_per_px};

  // Code assignment, row by row from the top left: every code once, then reuse. A reused code gets one of
  // a few orientations and must keep the neighbourhood rule: no ordered pair of codes may occur twice with
  // the same relative placement (offset and relative arm-0 direction, poster_identifiability.h), which on a
  // translation grid only a different orientation can avoid.
  const auto& book = CrossCodeBook();
  const IdentifiabilityOptions rule;
  struct Placed {
    Eigen::Vector2d offset;
    double angle;
  };
  std::map<std::pair<int, int>, std::vector<Placed>> pairs;  // (code of i, code of j) -> placements of j in i
  auto relative = [](const PosterCross& i, const Eigen::Vector2d& cj, double theta_j) {
    const Eigen::Vector2d d = cj - i.centre_mm;
    const double c = std::cos(i.orientation_rad), s = std::sin(i.orientation_rad);
    return Placed{{c * d.x() + s * d.y(), -s * d.x() + c * d.y()}, std::remainder(theta_j - i.orientation_rad, 2 * M_PI)};
  };
  auto clashes = [&](int code_a, int code_b, const Placed& p) {
    const auto it = pairs.find({code_a, code_b});
    if (it == pairs.end()) return false;
    for (const auto& q : it->second)
      if ((q.offset - p.offset).norm() < rule.position_tolerance_mm && std::abs(std::remainder(q.angle - p.angle, 2 * M_PI)) < rule.angle_tolerance_rad)
        return true;
    return false;
  };
  const std::array<double, 6> orientations_deg{0, 45, 22.5, 67.5, 11.25, 56.25};
  std::vector<int> code_of, uses(book.size(), 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int n = static_cast<int>(code_of.size());
      PosterCross cross;
      cross.id = n;
      cross.centre_mm = {map.area_min_mm.x() + reach + c * pitch_x, map.area_max_mm.y() - reach - r * pitch_y};
      if (cols == 1) cross.centre_mm.x() = 0.0;
      if (rows == 1) cross.centre_mm.y() = 0.0;
      cross.size_mm = o.cross_size_mm;
      cross.arm_width_mm = o.arm_width_fraction * o.cross_size_mm;
      cross.outline_mm = o.outline_mm;
      // Candidates: least-used codes first (ties from a start that moves along the book), each at the
      // orientations in order.
      std::vector<int> order(book.size());
      for (size_t q = 0; q < book.size(); ++q) order[q] = static_cast<int>((static_cast<size_t>(n) + q) % book.size());
      std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return uses[static_cast<size_t>(x)] < uses[static_cast<size_t>(y)]; });
      int chosen = -1;
      for (double angle_deg : orientations_deg) {
        for (int candidate : order) {
          cross.orientation_rad = angle_deg * M_PI / 180.0;
          bool ok = true;
          for (int m = 0; m < n && ok; ++m) {
            const PosterCross& other = map.crosses[static_cast<size_t>(m)];
            ok = !clashes(candidate, code_of[static_cast<size_t>(m)], relative(cross, other.centre_mm, other.orientation_rad)) &&
                 !clashes(code_of[static_cast<size_t>(m)], candidate, relative(other, cross.centre_mm, cross.orientation_rad));
          }
          if (ok) {
            chosen = candidate;
            break;
          }
        }
        if (chosen >= 0) break;
      }
      if (chosen < 0) throw std::invalid_argument("poster design: no code and orientation keeps every pair unique at cross " + std::to_string(n) + "; the area is too large for the code book");
      for (int m = 0; m < n; ++m) {
        const PosterCross& other = map.crosses[static_cast<size_t>(m)];
        pairs[{chosen, code_of[static_cast<size_t>(m)]}].push_back(relative(cross, other.centre_mm, other.orientation_rad));
        pairs[{code_of[static_cast<size_t>(m)], chosen}].push_back(relative(other, cross.centre_mm, cross.orientation_rad));
      }
      code_of.push_back(chosen);
      ++uses[static_cast<size_t>(chosen)];
      cross.arm_colours = book[static_cast<size_t>(chosen)];
      cross.features = CrossFeaturePoints(cross);
      map.crosses.push_back(std::move(cross));
    }
  }
  if (auto e = map.Check(); !e.empty()) throw std::logic_error("poster design produced an invalid map: " + e);
  return map;
}

namespace {

cv::Vec3b RegionBgr(const PosterCross& cross, CrossRegion region) {
  switch (region) {
    case CrossRegion::kOutside:
    case CrossRegion::kCentre: return {255, 255, 255};
    case CrossRegion::kOutline: return {kOutlineRgb[2], kOutlineRgb[1], kOutlineRgb[0]};
    default: return PaletteBgr(cross.arm_colours[static_cast<size_t>(static_cast<int>(region) - static_cast<int>(CrossRegion::kArm0))]);
  }
}

}  // namespace

cv::Mat RenderPosterArt(const PosterMap& map) {
  if (auto e = map.Check(); !e.empty()) throw std::invalid_argument("poster art: " + e);
  cv::Mat art(map.png_height_px, map.png_width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const double s = map.mm_per_px;
  for (const auto& cross : map.crosses) {
    double min_x = 1e30, max_x = -1e30, min_y = 1e30, max_y = -1e30;
    for (const auto& f : cross.features) {
      min_x = std::min(min_x, f.p_in_room.x());
      max_x = std::max(max_x, f.p_in_room.x());
      min_y = std::min(min_y, f.p_in_room.y());
      max_y = std::max(max_y, f.p_in_room.y());
    }
    const Eigen::Vector2d tl = map.RoomToPixel({min_x, max_y}), br = map.RoomToPixel({max_x, min_y});
    const int u0 = std::max(0, static_cast<int>(std::floor(tl.x())) - 1), u1 = std::min(art.cols - 1, static_cast<int>(std::ceil(br.x())) + 1);
    const int v0 = std::max(0, static_cast<int>(std::floor(tl.y())) - 1), v1 = std::min(art.rows - 1, static_cast<int>(std::ceil(br.y())) + 1);
    // A pixel whose four corners fall in one region lies wholly inside it when no region is thinner than a
    // pixel; only the others need the 4 x 4 area samples.
    const bool corner_test = s < 0.5 * cross.outline_mm;
    for (int v = v0; v <= v1; ++v) {
      auto* row = art.ptr<cv::Vec3b>(v);
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d p = map.PixelToRoom(u, v);
        if (corner_test) {
          const CrossRegion r0 = CrossRegionAt(cross, p + Eigen::Vector2d(-0.5 * s, -0.5 * s));
          if (r0 == CrossRegionAt(cross, p + Eigen::Vector2d(0.5 * s, -0.5 * s)) &&
              r0 == CrossRegionAt(cross, p + Eigen::Vector2d(-0.5 * s, 0.5 * s)) &&
              r0 == CrossRegionAt(cross, p + Eigen::Vector2d(0.5 * s, 0.5 * s))) {
            if (r0 != CrossRegion::kOutside) row[u] = RegionBgr(cross, r0);
            continue;
          }
        }
        cv::Vec3d sum(0, 0, 0);
        int outside = 0;
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            const Eigen::Vector2d q = p + s * Eigen::Vector2d((i + 0.5) / 4.0 - 0.5, (j + 0.5) / 4.0 - 0.5);
            const CrossRegion r = CrossRegionAt(cross, q);
            if (r == CrossRegion::kOutside) {
              ++outside;
              continue;
            }
            const cv::Vec3b c = RegionBgr(cross, r);
            sum += cv::Vec3d(c[0], c[1], c[2]);
          }
        // Blend over what is already there (white, or a neighbouring cross's edge).
        const cv::Vec3b old = row[u];
        sum += outside * cv::Vec3d(old[0], old[1], old[2]);
        row[u] = cv::Vec3b(cv::saturate_cast<uchar>(sum[0] / 16.0), cv::saturate_cast<uchar>(sum[1] / 16.0), cv::saturate_cast<uchar>(sum[2] / 16.0));
      }
    }
  }
  return art;
}

std::string PosterSvg(const PosterMap& map) {
  if (auto e = map.Check(); !e.empty()) throw std::invalid_argument("poster svg: " + e);
  const double w = map.area_max_mm.x() - map.area_min_mm.x(), h = map.area_max_mm.y() - map.area_min_mm.y();
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  auto pt = [&](const Eigen::Vector2d& p) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(3) << (p.x() - map.area_min_mm.x()) << "," << (map.area_max_mm.y() - p.y());
    return s.str();
  };
  auto rgb = [](const std::array<unsigned char, 3>& c) {
    return "rgb(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + ")";
  };
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- Smart-Trocar ceiling poster, true scale: print at 100 %, no fitting to the page. Room origin at the"
         " centre; x right, y up on the printed face. -->\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "mm\" height=\"" << h << "mm\" viewBox=\"0 0 " << w << " " << h << "\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << w << "\" height=\"" << h << "\" fill=\"rgb(255,255,255)\"/>\n";
  for (const auto& c : map.crosses) {
    const double a = 0.5 * c.size_mm, hw = 0.5 * c.arm_width_mm, t = c.outline_mm;
    const double cs = std::cos(c.orientation_rad), sn = std::sin(c.orientation_rad);
    auto at = [&](double x, double y) -> Eigen::Vector2d { return c.centre_mm + Eigen::Vector2d(cs * x - sn * y, sn * x + cs * y); };
    auto polygon = [&](const std::vector<Eigen::Vector2d>& pts, const std::string& fill) {
      out << "<polygon fill=\"" << fill << "\" points=\"";
      for (size_t i = 0; i < pts.size(); ++i) out << (i ? " " : "") << pt(pts[i]);
      out << "\"/>\n";
    };
    out << "<g id=\"cross" << c.id << "\">\n";
    std::vector<Eigen::Vector2d> silhouette;
    for (int k = 0; k < 4; ++k) {
      silhouette.push_back(c.features[static_cast<size_t>(6 + 2 * k)].p_in_room.head<2>());  // arm k end cw
      silhouette.push_back(c.features[static_cast<size_t>(5 + 2 * k)].p_in_room.head<2>());  // arm k end ccw
      silhouette.push_back(c.features[static_cast<size_t>(13 + k)].p_in_room.head<2>());     // corner k
    }
    polygon(silhouette, rgb(kOutlineRgb));
    const double in = hw - t;
    polygon({at(-in, -in), at(in, -in), at(in, in), at(-in, in)}, "rgb(255,255,255)");
    for (int k = 0; k < 4; ++k) {
      // Arm k's patch in the cross frame rotated by k * 90 degrees.
      const double ck = std::cos(k * M_PI_2), sk = std::sin(k * M_PI_2);
      auto arm = [&](double s_along, double r_across) -> Eigen::Vector2d { return at(ck * s_along - sk * r_across, sk * s_along + ck * r_across); };
      const auto& colour = PaletteAt(c.arm_colours[static_cast<size_t>(k)]).rgb;
      polygon({arm(hw, -in), arm(a - t, -in), arm(a - t, in), arm(hw, in)}, rgb({colour[0], colour[1], colour[2]}));
    }
    out << "</g>\n";
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace st::vision
