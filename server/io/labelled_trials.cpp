#include "server/io/labelled_trials.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "server/io/jigsaws.h"
#include "server/io/trial_loader.h"

namespace st::server {

analytics::SessionMetrics TrialMetrics(const std::filesystem::path& file, const analytics::SessionMetricsOptions& options) {
  return analytics::ComputeSessionMetrics(LoadTrialTracks(file), options);
}

LabelledTrialSet LoadLabelledTrials(const std::filesystem::path& meta, const std::filesystem::path& trials_dir,
                                    const std::string& task, const analytics::SessionMetricsOptions& options) {
  if (!std::filesystem::is_directory(trials_dir)) throw std::invalid_argument(trials_dir.string() + ": not a folder");
  const auto rows = ReadJigsawsMeta(meta);
  const std::string prefix = task.empty() ? "" : task + "_";
  LabelledTrialSet set;
  std::set<std::string> labelled;
  for (const auto& row : rows) {
    if (row.trial.rfind(prefix, 0) != 0) continue;
    labelled.insert(row.trial);
    std::filesystem::path file;
    for (const char* ext : {".txt", ".csv"})
      if (std::filesystem::is_regular_file(trials_dir / (row.trial + ext))) file = trials_dir / (row.trial + ext);
    if (file.empty()) {
      set.missing_files.push_back(row.trial);
      continue;
    }
    analytics::LabelledTrial t;
    t.name = row.trial;
    t.level = analytics::SkillLevelIndex(row.level);
    const auto parsed = ParseJigsawsTrialName(row.trial);
    t.group = parsed ? parsed->supertrial : -1;
    t.metrics = TrialMetrics(file, options).summary;
    set.trials.push_back(std::move(t));
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(trials_dir)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    if ((f.extension() == ".txt" || f.extension() == ".csv") && stem.rfind(prefix, 0) == 0 && !labelled.count(stem))
      set.unlabelled_files.push_back(f);
  }
  return set;
}

}  // namespace st::server
