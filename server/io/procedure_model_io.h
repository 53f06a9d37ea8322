// JSON form of a procedure model (analytics/timeline/procedure_model.h), so that a hospital can add a
// procedure type by writing one file. Format:
//   {"name": "...", "source": "...", "procedure_effect_sd": 0.2,
//    "total": {"log_mean": 7.6, "log_sd": 0.45}, "mean_total_s": 2400,
//    "phases": [{"name": "...", "duration": {"log_mean": 6.2, "log_sd": 0.6}, "presence": 1.0,
//                "gap": {"log_mean": 3.0, "log_sd": 1.0}, "gap_presence": 0.0,
//                "signature": {"grasper": 0.95, "hook": 0.9}}, ...]}      (phases in the expected order)
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "analytics/timeline/procedure_monitor.h"
#include "analytics/timeline/procedure_model.h"

namespace st::server {

// Throws std::invalid_argument naming `source` and the field that is missing or wrong.
analytics::ProcedureModel ParseProcedureModel(const std::string& json_text, const std::string& source);
analytics::ProcedureModel ReadProcedureModel(const std::filesystem::path& path);
std::string ProcedureModelToJson(const analytics::ProcedureModel& model);
void WriteProcedureModel(const analytics::ProcedureModel& model, const std::filesystem::path& path);
// Safety rules (analytics/timeline/safety_rules.h) as JSON; every field optional except the zones' own:
//   {"zones": [{"name": "cbd", "box": {"min_mm": [x, y, z], "max_mm": [x, y, z]}},
//              {"name": "artery", "sphere": {"centre_mm": [x, y, z], "radius_mm": 10}},
//              {"name": "floor", "half_space": {"point_mm": [x, y, z], "normal_mm": [0, 0, 1]}}],
//    "idle_types": ["grasper", "retractor"], "idle_limit_s": 300, "idle_radius_mm": 3,
//    "max_tip_speed_mm_s": 200, "speed_window_s": 0.2}          (room frame, mm; normal points into the zone)
analytics::SafetyRules ParseSafetyRules(const std::string& json_text, const std::string& source);
analytics::SafetyRules ReadSafetyRules(const std::filesystem::path& path);

// JSON of the monitor's outputs, with times as t_s (seconds since the session start) as DESIGN.md asks:
//   event      {"t_s", "kind", "port", "instrument", "type", "previous", "confidence"}
//   alert      {"t_s", "rule", "port", "instrument", "value", "detail"}
//   prediction {"t_s", "phase", "confidence", "elapsed_in_phase_s", "elapsed_s", "remaining_s",
//               "remaining_low_s", "remaining_high_s", "predicted_end_t_s", "end_low_t_s", "end_high_t_s"}
nlohmann::json EventToJson(const analytics::TimelineEvent& event);
nlohmann::json AlertToJson(const analytics::Alert& alert);
nlohmann::json PredictionToJson(const analytics::Prediction& prediction);

// The model compiled into the binary (schema/procedure_cholecystectomy.json).
analytics::ProcedureModel DefaultCholecystectomyModel();

}  // namespace st::server
