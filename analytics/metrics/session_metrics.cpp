#include "analytics/metrics/session_metrics.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <cstdint>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "analytics/metrics/metric_catalog.h"

namespace st::analytics {

std::string SessionMetricsOptions::Check() const {
  if (auto why = trajectory.Check(); !why.empty()) return "trajectory: " + why;
  if (auto why = metrics.Check(); !why.empty()) return "metrics: " + why;
  if (auto why = grasp.Check(); !why.empty()) return "grasp: " + why;
  if (max_threads < 0) return "max_threads must not be negative";
  return {};
}

std::optional<double> SessionMetrics::find(const std::string& name) const {
  for (const auto& v : summary)
    if (v.name == name) return v.value;
  return std::nullopt;
}

namespace {

std::map<std::string, double> Summarise(const std::vector<InstrumentMetrics>& ins, std::int64_t span_us) {
  std::map<std::string, double> out;
  if (ins.empty()) return out;
  double present = 0, path = 0, intent = 0;
  for (const auto& m : ins) present += m.present_time_s, path += m.path_length_mm, intent += m.economy_of_motion * m.path_length_mm;
  out["completion_time_s"] = static_cast<double>(span_us) * 1e-6;
  out["path_length_mm"] = path;
  if (path > 0) out["economy_of_motion"] = intent / path;
  if (present > 0) out["mean_speed_mm_s"] = path / present;
  // Sums over the instruments that know the quantity.
  auto sum = [&](const char* name, double InstrumentMetrics::*field) {
    double s = 0;
    bool any = false;
    for (const auto& m : ins)
      if (std::isfinite(m.*field)) s += m.*field, any = true;
    if (any) out[name] = s;
  };
  sum("depth_path_mm", &InstrumentMetrics::depth_path_mm);
  sum("angular_path_rad", &InstrumentMetrics::angular_path_rad);
  sum("gripper_path_rad", &InstrumentMetrics::gripper_path_rad);
  sum("submovements", &InstrumentMetrics::submovements);
  sum("idle_time_s", &InstrumentMetrics::idle_time_s);
  double peak = 0;
  for (const auto& m : ins) peak = std::max(peak, m.peak_speed_mm_s);
  out["peak_speed_mm_s"] = peak;
  // Means weighted by tracked time.
  auto weighted = [&](const char* name, double InstrumentMetrics::*field) {
    double s = 0, w = 0;
    for (const auto& m : ins)
      if (std::isfinite(m.*field) && m.present_time_s > 0) s += m.*field * m.present_time_s, w += m.present_time_s;
    if (w > 0) out[name] = s / w;
  };
  weighted("mean_acceleration_mm_s2", &InstrumentMetrics::mean_acceleration_mm_s2);
  weighted("log_dimensionless_jerk", &InstrumentMetrics::log_dimensionless_jerk);
  weighted("jerk_rms_mm_s3", &InstrumentMetrics::jerk_rms_mm_s3);
  weighted("sparc", &InstrumentMetrics::sparc);
  weighted("mean_curvature_radius_mm", &InstrumentMetrics::mean_curvature_radius_mm);
  weighted("bbox_area_mm2", &InstrumentMetrics::bbox_area_mm2);
  weighted("hull_area_mm2", &InstrumentMetrics::hull_area_mm2);
  weighted("bbox_volume_mm3", &InstrumentMetrics::bbox_volume_mm3);
  weighted("hf_energy_share", &InstrumentMetrics::hf_energy_share);
  weighted("mean_distance_to_centre_mm", &InstrumentMetrics::mean_distance_to_centre_mm);
  return out;
}

}  // namespace

SessionMetrics ComputeSessionMetrics(const std::vector<InstrumentTrack>& tracks, const SessionMetricsOptions& options,
                                     const std::optional<EegSignals>& eeg) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument("session metrics options: " + why);
  SessionMetrics out;
  // The two hands: the tracks of different ports observed longest. Only their trajectories are kept, so
  // that a long session holds one instrument's resampled data at a time besides them.
  std::size_t hand[2] = {SIZE_MAX, SIZE_MAX};
  for (std::size_t i = 0; i < tracks.size(); ++i)
    if (hand[0] == SIZE_MAX || tracks[i].size() > tracks[hand[0]].size()) hand[0] = i;
  for (std::size_t i = 0; i < tracks.size() && hand[0] != SIZE_MAX; ++i)
    if (tracks[i].port != tracks[hand[0]].port && (hand[1] == SIZE_MAX || tracks[i].size() > tracks[hand[1]].size())) hand[1] = i;
  std::optional<Trajectory> hand_trajectory[2];
  std::int64_t first = std::numeric_limits<std::int64_t>::max(), last = std::numeric_limits<std::int64_t>::min();
  // Each instrument on a worker (next index from a shared counter); results land in their slots, so the
  // order, and every number, is that of a sequential loop.
  std::vector<std::optional<InstrumentMetrics>> metrics(tracks.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < tracks.size();) {
      if (tracks[i].size() == 0) continue;
      try {
        Trajectory trajectory = BuildTrajectory(tracks[i], options.trajectory);
        metrics[i] = ComputeInstrumentMetrics(trajectory, options.metrics);
        for (int h = 0; h < 2; ++h)
          if (i == hand[h]) hand_trajectory[h] = std::move(trajectory);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const std::size_t hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::min<std::size_t>(tracks.size(), options.max_threads > 0 ? static_cast<std::size_t>(options.max_threads) : hardware);
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (!metrics[i]) continue;
    out.instruments.push_back(std::move(*metrics[i]));
    first = std::min(first, tracks[i].t_us.front());
    last = std::max(last, tracks[i].t_us.back());
  }
  std::map<std::string, double> values = Summarise(out.instruments, out.instruments.empty() ? 0 : last - first);
  int grasps = 0;
  double grasp_time_s = 0;
  bool any_gripper = false;
  for (const auto& track : tracks) {
    if (std::none_of(track.gripper_rad.begin(), track.gripper_rad.end(), [](double g) { return std::isfinite(g); })) continue;
    const GraspMetrics g = ComputeGrasps(track.t_us, track.gripper_rad, options.grasp);
    any_gripper = true;
    grasps += g.grasps;
    grasp_time_s += g.grasp_time_s;
  }
  if (any_gripper) {
    values["grasps"] = grasps;
    values["grasp_time_s"] = grasp_time_s;
  }
  if (hand_trajectory[0] && hand_trajectory[1]) {
    const bool in_order = hand[0] < hand[1];
    out.bimanual = ComputeBimanual(*hand_trajectory[in_order ? 0 : 1], *hand_trajectory[in_order ? 1 : 0]);
    if (out.bimanual) {
      values["mean_inter_tip_distance_mm"] = out.bimanual->mean_inter_tip_distance_mm;
      values["speed_correlation"] = out.bimanual->speed_correlation;
      values["dominant_hand_share"] = out.bimanual->dominant_hand_share;
    }
  }
  if (eeg) {
    out.attention_meditation_similarity = AttentionMeditationSimilarity(*eeg);
    values["attention_meditation_similarity"] = *out.attention_meditation_similarity;
  }
  for (const MetricInfo& info : MetricCatalog()) {
    const auto it = values.find(info.name);
    if (it != values.end() && std::isfinite(it->second)) out.summary.push_back({info.name, it->second});
  }
  return out;
}

SessionMetrics ComputeSessionMetrics(const std::vector<InstrumentSample>& samples, const SessionMetricsOptions& options,
                                     const std::optional<EegSignals>& eeg) {
  return ComputeSessionMetrics(TracksFromSamples(samples), options, eeg);
}

}  // namespace st::analytics
