#include "server/io/fls_table.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "server/io/csv_rows.h"

namespace st::server {

namespace {

constexpr const char* kHeader =
    "task,proficiency_time_s,proficiency_accuracy_criterion,proficiency_repetitions,mean_time_all_pgy5_s,"
    "sd_time_all_pgy5_s,mean_time_pass_group_s,self_study_goal_s,max_time_limit_s";

}  // namespace

std::vector<analytics::FlsTask> ReadFlsTable(std::istream& in, const std::string& source) {
  std::vector<analytics::FlsTask> tasks;
  ForEachCsvRow(in, source, kHeader, [&](const CsvLine& f) {
    f.expect_columns(9);
    analytics::FlsTask t;
    t.name = f.text(0);
    if (t.name.empty()) f.fail(0, "task", "must not be empty");
    t.proficiency_time_s = f.number(1, "proficiency_time_s");
    if (t.proficiency_time_s <= 0) f.fail(1, "proficiency_time_s", "must be positive");
    t.accuracy_criterion = f.text(2);
    try {
      t.rule = analytics::ParseFlsRepetitionRule(f.text(3));
    } catch (const std::invalid_argument& e) {
      f.fail(3, "proficiency_repetitions", e.what());
    }
    t.mean_time_pgy5_s = f.number(4, "mean_time_all_pgy5_s");
    t.sd_time_pgy5_s = f.number(5, "sd_time_all_pgy5_s");
    const double max = f.optional_number(8, "max_time_limit_s");
    if (!std::isnan(max)) t.max_time_s = max;
    if (!(t.cutoff_time_s() > t.proficiency_time_s)) f.fail(8, "max_time_limit_s", "must exceed the proficiency time");
    tasks.push_back(std::move(t));
  });
  return tasks;
}

std::vector<analytics::FlsTask> ReadFlsTable(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadFlsTable(in, path.string());
}

}  // namespace st::server
