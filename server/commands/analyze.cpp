// smart-trocar analyze TRIAL: the dexterity metrics of one recorded trial (tool CSV or JIGSAWS kinematics)
// as JSON: the session summary with units, per-instrument metrics and two-handed measures.
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/eeg_csv.h"
#include "server/io/metrics_json.h"
#include "server/io/trial_loader.h"

namespace {

int Analyze(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar analyze [--format auto|tool-csv|jigsaws] [--rate HZ] [--cutoff HZ] [--eeg CSV] TRIAL",
                     "Prints the dexterity metrics of a trial as JSON (formulas: analytics/metrics/instrument_metrics.h).");
  args.option("format", "FORMAT", "trial format: auto, tool-csv or jigsaws", "auto")
      .option("rate", "HZ", "uniform resampling rate", "30")
      .option("cutoff", "HZ", "zero-phase smoothing cut-off", "6")
      .option("eeg", "CSV", "EEG eSense signals (t_s,attention,meditation) for the attention/meditation similarity")
      .positionals("TRIAL", "tool CSV or JIGSAWS kinematics file", 1, 1);
  args.parse(argv);
  st::analytics::SessionMetricsOptions options;
  options.trajectory.rate_hz = args.get_double("rate");
  options.trajectory.smoothing_cutoff_hz = args.get_double("cutoff");
  if (const std::string why = options.Check(); !why.empty()) throw st::cli::UsageError(why);
  const std::string trial = args.positional()[0];
  const auto tracks = st::server::LoadTrialTracks(trial, st::server::ParseTrialFormat(args.get("format")));
  std::optional<st::analytics::EegSignals> eeg;
  if (const auto file = args.get_optional("eeg")) eeg = st::server::ReadEegCsv(*file);
  const auto metrics = st::analytics::ComputeSessionMetrics(tracks, options, eeg);
  if (metrics.instruments.empty()) throw std::invalid_argument(trial + ": no instrument with a tip position");
  nlohmann::json out = st::server::ToJson(metrics);
  out["trial"] = trial;
  out["options"] = {{"rate_hz", options.trajectory.rate_hz}, {"smoothing_cutoff_hz", options.trajectory.smoothing_cutoff_hz},
                    {"max_gap_s", options.trajectory.max_gap_s}, {"idle_speed_mm_s", options.metrics.idle_speed_mm_s}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kAnalyze("", "analyze", "dexterity metrics of a trial (tool CSV or JIGSAWS) as JSON", Analyze);

}  // namespace
