#include "analytics/trajectory/gripper_signal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::analytics {

std::string GripperAttachOptions::Check() const {
  if (!(max_gap_s > 0)) return "max_gap_s must be positive";
  if (median_readings < 1 || median_readings % 2 == 0) return "median_readings must be odd and positive";
  return "";
}

std::size_t AttachGripper(InstrumentTrack& track, const GripperSignal& signal, const GripperAttachOptions& options) {
  if (auto why = options.Check(); !why.empty()) throw std::invalid_argument("gripper signal: " + why);
  if (signal.t_us.size() != signal.opening_rad.size()) throw std::invalid_argument("gripper signal: times and openings differ in length");
  for (std::size_t i = 1; i < signal.t_us.size(); ++i)
    if (signal.t_us[i] <= signal.t_us[i - 1]) throw std::invalid_argument("gripper signal: times must increase (reading " + std::to_string(i) + ")");
  // Only the readings with a known opening take part: a lost frame is a gap, not a zero.
  const auto half = static_cast<std::ptrdiff_t>(options.median_readings / 2);
  const auto n = static_cast<std::ptrdiff_t>(signal.t_us.size());
  std::vector<std::int64_t> t;
  std::vector<double> g, window;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!std::isfinite(signal.opening_rad[static_cast<std::size_t>(i)])) continue;
    window.clear();
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - half); j <= std::min(n - 1, i + half); ++j)
      if (std::isfinite(signal.opening_rad[static_cast<std::size_t>(j)])) window.push_back(signal.opening_rad[static_cast<std::size_t>(j)]);
    std::nth_element(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2), window.end());
    t.push_back(signal.t_us[static_cast<std::size_t>(i)]);
    g.push_back(window[window.size() / 2]);
  }
  const auto max_gap_us = static_cast<std::int64_t>(std::llround(options.max_gap_s * 1e6));
  track.gripper_rad.assign(track.size(), InstrumentSample::kUnknown);
  std::size_t known = 0;
  for (std::size_t k = 0; k < track.size(); ++k) {
    const std::int64_t at = track.t_us[k];
    const auto hi = std::lower_bound(t.begin(), t.end(), at);
    if (hi == t.end()) continue;
    const auto j = static_cast<std::size_t>(hi - t.begin());
    if (*hi == at) {
      track.gripper_rad[k] = g[j], ++known;
      continue;
    }
    if (j == 0 || t[j] - t[j - 1] > max_gap_us) continue;
    const double w = static_cast<double>(at - t[j - 1]) / static_cast<double>(t[j] - t[j - 1]);
    track.gripper_rad[k] = (1 - w) * g[j - 1] + w * g[j], ++known;
  }
  return known;
}

}  // namespace st::analytics
