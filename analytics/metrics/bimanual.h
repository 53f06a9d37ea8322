// Two-handed measures between the trajectories of two instruments, on the times both are tracked.
//   mean_inter_tip_distance_mm  mean |p_a(t) - p_b(t)|, mm
//   speed_correlation           Pearson correlation of s_a(t) and s_b(t), -1..1 (coordinated hands move together)
//   dominant_hand_share         max(L_a, L_b) / (L_a + L_b) of the path lengths, 0.5..1 (1 = one hand does all)
//   common_time_s               time both are tracked, s
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <optional>
#include <vector>

#include "analytics/metrics/instrument_metrics.h"

namespace st::analytics {

struct BimanualMetrics {
  std::string first, second;  // port or arm names
  double mean_inter_tip_distance_mm = 0, speed_correlation = 0, dominant_hand_share = 0, common_time_s = 0;
};

// The measures for trajectories a and b; nullopt when they share fewer than 10 sampled instants.
std::optional<BimanualMetrics> ComputeBimanual(const Trajectory& a, const Trajectory& b);

// The two trajectories of different ports tracked longest, as indices, or nullopt when there are no two.
std::optional<std::pair<std::size_t, std::size_t>> SelectBimanualPair(const std::vector<Trajectory>& trajectories);

}  // namespace st::analytics
