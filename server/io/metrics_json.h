// JSON views of metrics and skill scores, shared by the analyze, score and eval commands and the API.
// Non-finite numbers become null. Thread-safety: free functions; safe from any thread.
#pragma once
#include <nlohmann/json.hpp>

#include "analytics/metrics/session_metrics.h"
#include "analytics/scoring/cohort.h"

namespace st::server {

nlohmann::json ToJson(const analytics::InstrumentMetrics& m);
// {"summary": {name: value}, "units": {name: unit}, "instruments": [...], "bimanual": {...} | null}
nlohmann::json ToJson(const analytics::SessionMetrics& m);
// {"level", "probabilities": {"N","I","E"}, "reference_level", "metrics": {name: {value, unit, expert_mean,
//  expert_sd, z, percentile}}, "practice": [{metric, behind_sd, advice}], "imputed": [...]}
nlohmann::json ToJson(const analytics::SkillScore& s);

// A finite number, or null.
nlohmann::json Number(double v);

}  // namespace st::server
