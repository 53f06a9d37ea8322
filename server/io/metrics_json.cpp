#include "server/io/metrics_json.h"

#include <cmath>

#include "analytics/metrics/metric_catalog.h"

namespace st::server {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json ToJson(const analytics::InstrumentMetrics& m) {
  return {{"port", m.port},
          {"code", m.code},
          {"instrument", m.instrument},
          {"completion_time_s", Number(m.completion_time_s)},
          {"present_time_s", Number(m.present_time_s)},
          {"path_length_mm", Number(m.path_length_mm)},
          {"depth_path_mm", Number(m.depth_path_mm)},
          {"economy_of_motion", Number(m.economy_of_motion)},
          {"mean_speed_mm_s", Number(m.mean_speed_mm_s)},
          {"peak_speed_mm_s", Number(m.peak_speed_mm_s)},
          {"mean_acceleration_mm_s2", Number(m.mean_acceleration_mm_s2)},
          {"log_dimensionless_jerk", Number(m.log_dimensionless_jerk)},
          {"jerk_rms_mm_s3", Number(m.jerk_rms_mm_s3)},
          {"sparc", Number(m.sparc)},
          {"submovements", Number(m.submovements)},
          {"idle_time_s", Number(m.idle_time_s)},
          {"mean_curvature_radius_mm", Number(m.mean_curvature_radius_mm)},
          {"bbox_area_mm2", Number(m.bbox_area_mm2)},
          {"hull_area_mm2", Number(m.hull_area_mm2)},
          {"bbox_volume_mm3", Number(m.bbox_volume_mm3)},
          {"hf_energy_share", Number(m.hf_energy_share)},
          {"mean_distance_to_centre_mm", Number(m.mean_distance_to_centre_mm)},
          {"angular_path_rad", Number(m.angular_path_rad)},
          {"gripper_path_rad", Number(m.gripper_path_rad)}};
}

nlohmann::json ToJson(const analytics::SessionMetrics& m) {
  nlohmann::json summary = nlohmann::json::object(), units = nlohmann::json::object();
  for (const auto& v : m.summary) {
    summary[v.name] = Number(v.value);
    if (const auto* info = analytics::FindMetric(v.name)) units[v.name] = info->unit;
  }
  nlohmann::json instruments = nlohmann::json::array();
  for (const auto& i : m.instruments) instruments.push_back(ToJson(i));
  nlohmann::json bimanual = nullptr;
  if (m.bimanual)
    bimanual = {{"first", m.bimanual->first},
                {"second", m.bimanual->second},
                {"mean_inter_tip_distance_mm", Number(m.bimanual->mean_inter_tip_distance_mm)},
                {"speed_correlation", Number(m.bimanual->speed_correlation)},
                {"dominant_hand_share", Number(m.bimanual->dominant_hand_share)},
                {"common_time_s", Number(m.bimanual->common_time_s)}};
  return {{"summary", summary}, {"units", units}, {"instruments", instruments}, {"bimanual", bimanual}};
}

nlohmann::json ToJson(const analytics::SkillScore& s) {
  nlohmann::json probabilities = nlohmann::json::object();
  for (std::size_t i = 0; i < 3; ++i) probabilities[analytics::kSkillLevels[i]] = Number(s.probabilities[i]);
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& m : s.metrics)
    metrics[m.name] = {{"value", Number(m.value)},           {"unit", m.unit}, {"expert_mean", Number(m.expert_mean)},
                       {"expert_sd", Number(m.expert_sd)}, {"z", Number(m.z)}, {"percentile", Number(m.percentile)}};
  nlohmann::json practice = nlohmann::json::array();
  for (const auto& p : s.practice) practice.push_back({{"metric", p.name}, {"behind_sd", Number(p.behind_sd)}, {"advice", p.sentence}});
  return {{"level", s.level},     {"probabilities", probabilities}, {"reference_level", s.reference_level},
          {"metrics", metrics},   {"practice", practice},           {"imputed", s.imputed}};
}

}  // namespace st::server
