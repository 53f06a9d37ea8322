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

#include "analytics/timeline/procedure_model.h"

namespace st::server {

// Throws std::invalid_argument naming `source` and the field that is missing or wrong.
analytics::ProcedureModel ParseProcedureModel(const std::string& json_text, const std::string& source);
analytics::ProcedureModel ReadProcedureModel(const std::filesystem::path& path);
std::string ProcedureModelToJson(const analytics::ProcedureModel& model);
void WriteProcedureModel(const analytics::ProcedureModel& model, const std::filesystem::path& path);
// The model compiled into the binary (schema/procedure_cholecystectomy.json).
analytics::ProcedureModel DefaultCholecystectomyModel();

}  // namespace st::server
