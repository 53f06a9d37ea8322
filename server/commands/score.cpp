// smart-trocar score --cohort cohort.json TRIAL: skill level (N, I, E) with probabilities, z-scores and
// percentiles of every metric against the cohort's experts, and the three metrics most worth practising.
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/cohort_json.h"
#include "server/io/labelled_trials.h"
#include "server/io/metrics_json.h"

namespace {

int Score(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar score --cohort cohort.json TRIAL", "Scores a trial (tool CSV or JIGSAWS kinematics) against a cohort.");
  args.option("cohort", "FILE", "cohort JSON from smart-trocar cohort build", std::nullopt, true)
      .positionals("TRIAL", "trial file", 1, 1);
  args.parse(argv);
  const auto cohort = st::server::LoadCohort(args.get("cohort"));
  const std::string trial = args.positional()[0];
  const auto metrics = st::server::TrialMetrics(trial);
  if (metrics.instruments.empty()) throw std::invalid_argument(trial + ": no instrument with a tip position");
  nlohmann::json out = st::server::ToJson(st::analytics::ScoreTrial(cohort, metrics.summary));
  out["trial"] = trial;
  out["task"] = cohort.task;
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kScore("", "score", "skill level, z-scores and practice advice for a trial against a cohort", Score);

}  // namespace
