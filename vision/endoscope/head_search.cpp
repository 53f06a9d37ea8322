#include "vision/endoscope/head_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

bool Clipped(const cv::Vec3b& v, double level) { return v[0] >= level && v[1] >= level && v[2] >= level; }

}  // namespace

std::string HeadSearchOptions::Check() const {
  if (!(head_width_ratio > 0 && head_width_ratio <= 1)) return "head_width_ratio must be in (0, 1]";
  if (!(core_ratio > 0 && core_ratio <= 1)) return "core_ratio must be in (0, 1]";
  if (!(max_gap_ratio >= 0)) return "max_gap_ratio must not be negative";
  if (!(max_head_ratio > 0)) return "max_head_ratio must be positive";
  if (!(clipped_level > 0 && clipped_level <= 255)) return "clipped_level must be in (0, 255]";
  if (!(back_off_ratio >= 0)) return "back_off_ratio must not be negative";
  if (!(tip_inset_ratio >= 0 && tip_inset_ratio < 1)) return "tip_inset_ratio must be in [0, 1)";
  return "";
}

std::optional<HeadEnds> SearchHead(const cv::Mat& bgr, double max_chroma, const ImageLine& axis,
                                   const Eigen::Vector2d& rough_end_px, const Eigen::Vector2d& rough_distal_px, bool rough_run_bounded,
                                   double tube_width_px, double w,
                                   const cv::Rect& fov, const HeadSearchOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("HeadSearchOptions: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("SearchHead needs an 8-bit BGR image");
  const cv::Rect view = fov & cv::Rect(0, 0, bgr.cols, bgr.rows);
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= view.x && p.y() >= view.y && p.x() < view.x + view.width && p.y() < view.y + view.height;
  };
  if (!(w >= 2) || !(tube_width_px > 0)) return std::nullopt;
  const Eigen::Vector2d to_tip = -axis.dir, across(-to_tip.y(), to_tip.x());
  // The start: back from the rough end towards the handle, but not out of the view.
  const Eigen::Vector2d end = axis.point_px + (rough_end_px - axis.point_px).dot(to_tip) * to_tip;
  double back = 0;
  while (back < o.back_off_ratio * w && inside(end - (back + 1) * to_tip)) back += 1;
  const Eigen::Vector2d start = end - back * to_tip;
  if (!inside(start)) return std::nullopt;

  // The walk ends within max_gap of the rough distal end: beyond it the rough run found tissue, and
  // tissue paler than the region threshold continues many tools (unbounded, the run follows it).
  // A rough run cut by its box (rough_run_bounded) ended at the box: the walk goes on only when the
  // full-width tube itself continues over a tube width past that point (a box holding only the handle
  // part of the shaft); otherwise it is bounded there as well.
  const double rough_u = back + std::max(0.0, (rough_distal_px - end).dot(to_tip));
  const double u_max = back + (o.max_head_ratio + o.max_gap_ratio + 1.0) * w;
  const double u1 = std::min(u_max, rough_u + o.max_gap_ratio * tube_width_px);
  const double u_window = rough_run_bounded ? std::max(u1, 2.0 * u_max) : u1;
  // The window of the walk up to u_end, converted to Lab once; grown only when a bounded run goes on (the
  // Lab conversion of a window is most of the search's cost).
  cv::Rect window;
  cv::Mat lab;
  auto prepare = [&](double u_end) {
    std::vector<cv::Point> corners;
    for (double uu : {0.0, u_end}) {
      for (double v : {-0.8 * w, 0.8 * w}) {
        const Eigen::Vector2d p = start + uu * to_tip + v * across;
        corners.emplace_back(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
      }
    }
    window = (cv::boundingRect(corners) + cv::Size(2, 2)) & view;
    if (window.width >= 2 && window.height >= 2) cv::cvtColor(bgr(window), lab, cv::COLOR_BGR2Lab);
  };
  prepare(u1 + 1.0);
  if (window.width < 2 || window.height < 2) return std::nullopt;
  const float c2 = static_cast<float>(max_chroma * max_chroma);
  // 0 tissue or outside, 1 tool, 2 clipped.
  auto classify = [&](const Eigen::Vector2d& p) {
    if (p.x() < window.x || p.y() < window.y) return 0;
    const int x = static_cast<int>(p.x()) - window.x, y = static_cast<int>(p.y()) - window.y;
    if (x >= window.width || y >= window.height) return 0;
    if (Clipped(bgr.at<cv::Vec3b>(y + window.y, x + window.x), o.clipped_level)) return 2;
    const cv::Vec3b l = lab.at<cv::Vec3b>(y, x);
    const float a = static_cast<float>(l[1]) - 128.f, b = static_cast<float>(l[2]) - 128.f;
    return a * a + b * b < c2 ? 1 : 0;
  };
  const double narrow = o.head_width_ratio * tube_width_px, sustain = 0.5 * tube_width_px;
  const double core = o.core_ratio * tube_width_px, max_gap = o.max_gap_ratio * tube_width_px;
  double distal_u = 0, gap = 0, end_u = -1, narrow_since = -1;
  // Across, a sample per pixel up to 32 per silhouette width (a close shaft is 100 px wide; its jaws are
  // still several samples thick).
  const double dv = std::max(1.0, w / 32.0);
  const int half = static_cast<int>(std::ceil(0.75 * w / dv));
  std::vector<int> profile;
  bool extended = false;
  for (double u = 0; u <= u_window; u += 1.0) {
    // Past u1, only a bounded rough run whose tube is still at full width there goes on.
    if (u > u1 && !extended) {
      if (!(rough_run_bounded && end_u < 0 && narrow_since < 0)) break;
      extended = true;
      prepare(u_window);
    }
    const Eigen::Vector2d q = start + u * to_tip;
    if (!inside(q)) break;
    // Classes across the axis; a clipped run touching a tool pixel is the tool's own highlight (a metal
    // jaw or tube shines along its length), one surrounded by tissue is a highlight of the tissue.
    profile.clear();
    for (int k = -half; k <= half; ++k) profile.push_back(classify(q + (k * dv) * across));
    for (int pass = 0; pass < 2; ++pass) {
      int last = 0;
      for (size_t k = 0; k < profile.size(); ++k) {
        const size_t i = pass == 0 ? k : profile.size() - 1 - k;
        if (profile[i] == 2 && last == 1) profile[i] = 1;
        if (profile[i] != 2) last = profile[i];
      }
    }
    const double on = dv * static_cast<double>(std::count(profile.begin(), profile.end(), 1));
    // The jaws: on the axis or core widths off it (open prongs).
    auto at = [&](double v) { return profile[static_cast<size_t>(std::clamp(static_cast<int>(std::lround(v / dv)) + half, 0, 2 * half))]; };
    const bool core_tool = at(0) == 1 || at(core) == 1 || at(-core) == 1;
    if (core_tool) {
      distal_u = u;
      gap = 0;
    } else if ((gap += 1.0) > max_gap) {
      break;
    }
    if (end_u < 0) {
      if (on < narrow) {
        if (narrow_since < 0) narrow_since = u;
        if (u - narrow_since >= sustain) end_u = narrow_since;
      } else {
        narrow_since = -1;
      }
    }
    if (end_u >= 0 && u - end_u > o.max_head_ratio * tube_width_px) break;
  }
  if (end_u < 0 || end_u > distal_u) end_u = distal_u;
  HeadEnds ends;
  ends.shaft_end_px = start + end_u * to_tip;
  ends.distal_px = start + distal_u * to_tip;
  ends.tip_px = start + (distal_u - std::min(o.tip_inset_ratio * w, distal_u - end_u)) * to_tip;
  ends.head_px = 0.5 * (ends.shaft_end_px + ends.distal_px);
  return ends;
}

}  // namespace st::vision
