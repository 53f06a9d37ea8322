// Labelled trials for cohorts: a JIGSAWS-format meta file (trial, level, GRS...) joined with the trial files
// of a folder (<trial>.txt JIGSAWS kinematics or <trial>.csv tool CSV), metrics computed for each.
// Thread-safety: free functions; safe from any thread.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analytics/metrics/session_metrics.h"
#include "analytics/scoring/cohort.h"

namespace st::server {

struct LabelledTrialSet {
  std::vector<analytics::LabelledTrial> trials;        // meta rows of the task with a trial file
  std::vector<std::string> missing_files;              // meta rows of the task without a file
  std::vector<std::filesystem::path> unlabelled_files;  // files of the task without a meta row
};

// task empty = every meta row. group = the JIGSAWS supertrial parsed from the trial name, -1 otherwise.
// Throws std::invalid_argument for a bad meta file, a missing folder or a bad trial file (naming it).
LabelledTrialSet LoadLabelledTrials(const std::filesystem::path& meta, const std::filesystem::path& trials_dir,
                                    const std::string& task, const analytics::SessionMetricsOptions& options = {});

// Session metrics of one trial file (format detected as in trial_loader.h).
analytics::SessionMetrics TrialMetrics(const std::filesystem::path& file, const analytics::SessionMetricsOptions& options = {});

}  // namespace st::server
