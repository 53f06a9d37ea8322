// The FLS reference table (../shared/data/fls/fls_reference_values.csv):
//   task,proficiency_time_s,proficiency_accuracy_criterion,proficiency_repetitions,mean_time_all_pgy5_s,
//   sd_time_all_pgy5_s,mean_time_pass_group_s,self_study_goal_s,max_time_limit_s
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <vector>

#include "analytics/fls/fls.h"

namespace st::server {

// Throws std::invalid_argument naming the line and column of the first problem (header, column count,
// number, repetition rule, empty file).
std::vector<analytics::FlsTask> ReadFlsTable(std::istream& in, const std::string& source);
std::vector<analytics::FlsTask> ReadFlsTable(const std::filesystem::path& path);

}  // namespace st::server
