// smart-trocar cohort build --labels META --trials DIR --task NAME --out cohort.json: learns a cohort
// (reference distributions per level, a skill classifier chosen by cross-validation) from labelled trials.
// META is the JIGSAWS meta-file format (trial, level N/I/E, GRS...); DIR holds <trial>.txt (JIGSAWS
// kinematics) or <trial>.csv (tool CSV) files.
#include <fstream>
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/cohort_json.h"
#include "server/io/labelled_trials.h"

namespace {

int CohortBuild(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar cohort build --labels META --trials DIR --task NAME --out cohort.json",
                     "Learns per-level reference distributions and a cross-validated skill classifier from labelled trials.");
  args.option("labels", "META", "meta file: trial, level (N/I/E), GRS ...", std::nullopt, true)
      .option("trials", "DIR", "folder of trial files named <trial>.txt or <trial>.csv", std::nullopt, true)
      .option("task", "NAME", "task prefix of the trial names (e.g. Suturing)", std::nullopt, true)
      .option("out", "FILE", "cohort JSON to write", std::nullopt, true);
  args.parse(argv);
  const auto set = st::server::LoadLabelledTrials(args.get("labels"), args.get("trials"), args.get("task"));
  if (!set.missing_files.empty())
    std::cerr << "smart-trocar cohort build: " << set.missing_files.size() << " labelled trials have no file (first: "
              << set.missing_files.front() << ")\n";
  const auto cohort = st::analytics::BuildCohort(args.get("task"), set.trials);
  const std::string out_path = args.get("out");
  std::ofstream out(out_path);
  if (!out) throw std::invalid_argument(out_path + ": cannot be written");
  out << st::server::CohortToJson(cohort).dump(1) << "\n";
  if (!out) throw std::runtime_error(out_path + ": write failed");
  const auto& best = cohort.selection[cohort.chosen];
  std::cout << nlohmann::json{{"cohort", out_path},
                              {"task", cohort.task},
                              {"trials", cohort.trials.size()},
                              {"features", cohort.features.size()},
                              {"model", best.spec.name()},
                              {"cv_accuracy", best.accuracy}}
                   .dump()
            << "\n";
  return 0;
}

const st::cli::RegisterCommand kCohortBuild("cohort", "build", "learn a skill cohort from labelled trials", CohortBuild);

}  // namespace
