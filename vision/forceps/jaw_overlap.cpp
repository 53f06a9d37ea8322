#include "vision/forceps/jaw_overlap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vision/forceps/shaft_axis.h"

namespace st::vision {

std::string JawOverlapOptions::Check() const {
  if (!(half_width_per_length > 0 && half_width_per_length < 0.5)) return "half_width_per_length must be in (0, 0.5)";
  if (!(first_station_jaws > 0 && first_station_jaws < 1)) return "first_station_jaws must be in (0, 1)";
  if (!(min_offset_px > 0) || min_stations < 1 || !(min_step > 0)) return "min_offset_px, min_stations and min_step must be positive";
  return "";
}

std::optional<Eigen::Vector2d> FindTipOverJaw(const cv::Mat& bgr, const Eigen::Vector2d& joint, const Eigen::Vector2d& tip,
                                              const JawOverlapOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("jaw overlap: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("jaw overlap: the image must be 8-bit BGR");
  const Eigen::Vector2d ct = tip - joint;
  const double length = ct.norm();
  const double h = std::max(1.5, options.half_width_per_length * length);
  const double first = options.first_station_jaws * length, last = length - h;  // the longer jaw's rounded end starts at `last`
  const int reference = std::max(3, static_cast<int>(std::ceil(h)));             // stations of the longer jaw alone
  if (last - first < reference + options.min_stations + 1) return std::nullopt;
  const Eigen::Vector2d u = ct / length, n(-u.y(), u.x());
  const int half = static_cast<int>(std::ceil(3.0 * h + 2.0));
  // Edge offsets per station, side 0 towards -n, side 1 towards +n; NaN where no edge pair was found.
  std::vector<double> along, edge[2];
  for (double s = first; s <= last + 1e-9; s += 1.0) {
    const auto e = ShaftProfileEdges(bgr, joint + s * u, u, n, half, options.min_step);
    along.push_back(s);
    edge[0].push_back(e ? e->x() : std::nan(""));
    edge[1].push_back(e ? e->y() : std::nan(""));
  }
  const int stations = static_cast<int>(along.size());
  std::optional<Eigen::Vector2d> best;
  double best_offset = 0;
  for (int side = 0; side < 2; ++side) {
    const double outward = side == 0 ? -1.0 : 1.0;
    // The longer jaw's own edge: the innermost of its last stations (the shorter jaw can only push it out).
    double ref = 1e300;
    int seen = 0;
    for (int k = stations - reference; k < stations; ++k)
      if (!std::isnan(edge[side][k])) ref = std::min(ref, outward * edge[side][k]), ++seen;
    if (seen < 2) continue;
    // From the end backwards: past the stations back on the longer jaw's edge, the run that stands out.
    int k = stations - 1;
    while (k >= 0 && (std::isnan(edge[side][k]) || outward * edge[side][k] - ref < options.min_offset_px)) --k;
    int run = 0, peak = -1;
    double peak_offset = 0;
    for (; k >= 0 && !std::isnan(edge[side][k]) && outward * edge[side][k] - ref >= options.min_offset_px; --k, ++run) {
      const double offset = outward * edge[side][k] - ref;
      if (offset > peak_offset) peak_offset = offset, peak = k;
    }
    if (run < options.min_stations || peak < 0 || peak_offset <= best_offset) continue;
    best_offset = peak_offset;
    best = joint + along[static_cast<size_t>(peak)] * u + outward * peak_offset * n;
  }
  return best;
}

}  // namespace st::vision
