// The cohort file (cohort.json) written by `smart-trocar cohort build` and read by `smart-trocar score`
// and the service: features, standardiser, the chosen classifier with its parameters, every candidate's
// cross-validated score and the per-level reference distributions.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analytics/scoring/cohort.h"

namespace st::server {

nlohmann::json CohortToJson(const analytics::Cohort& cohort);
// Throws std::invalid_argument naming the field that is missing or malformed.
analytics::Cohort CohortFromJson(const nlohmann::json& json, const std::string& source);
analytics::Cohort LoadCohort(const std::filesystem::path& path);

}  // namespace st::server
