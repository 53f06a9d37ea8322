// smart-trocar analyze TRIAL: the dexterity metrics of one recorded trial (tool CSV or JIGSAWS kinematics)
// as JSON: the session summary with units, per-instrument metrics and two-handed measures. --gripper adds
// the jaw opening of `track --forceps` to one port's instrument, so that its grasps are counted and timed.
#include <cmath>
#include <iostream>
#include <set>

#include "analytics/trajectory/gripper_signal.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/eeg_csv.h"
#include "server/io/forceps_csv.h"
#include "server/io/metrics_json.h"
#include "server/io/trial_loader.h"

namespace {

// The jaw opening of `track --forceps` onto the instruments of one port (the only port when the trial has
// one), its clock shifted by offset_s onto the trial's. Returns the samples that received an opening.
std::size_t AttachForcepsGripper(std::vector<st::analytics::InstrumentTrack>& tracks, const std::string& file,
                                 const std::optional<std::string>& port, double offset_s) {
  std::set<std::string> ports;
  for (const auto& t : tracks) ports.insert(t.port);
  std::string chosen;
  if (port) {
    if (!ports.count(*port)) throw st::cli::UsageError("--gripper-port " + *port + ": the trial has no such port");
    chosen = *port;
  } else if (ports.size() == 1) {
    chosen = *ports.begin();
  } else {
    throw st::cli::UsageError("the trial has " + std::to_string(ports.size()) + " ports: say which one --gripper belongs to with --gripper-port");
  }
  st::analytics::GripperSignal signal = st::server::ReadForcepsGripper(file);
  const auto offset_us = static_cast<std::int64_t>(std::llround(offset_s * 1e6));
  for (auto& t : signal.t_us) t += offset_us;
  std::size_t known = 0;
  for (auto& track : tracks)
    if (track.port == chosen) known += st::analytics::AttachGripper(track, signal);
  return known;
}

int Analyze(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar analyze [--format auto|tool-csv|jigsaws] [--rate HZ] [--cutoff HZ] [--eeg CSV] [--gripper CSV [--gripper-port PORT]] TRIAL",
                     "Prints the dexterity metrics of a trial as JSON (formulas: analytics/metrics/instrument_metrics.h).");
  args.option("format", "FORMAT", "trial format: auto, tool-csv or jigsaws", "auto")
      .option("rate", "HZ", "uniform resampling rate", "30")
      .option("cutoff", "HZ", "zero-phase smoothing cut-off", "6")
      .option("eeg", "CSV", "EEG eSense signals (t_s,attention,meditation) for the attention/meditation similarity")
      .option("gripper", "CSV", "forceps CSV of `track --forceps`: its jaw opening is the gripper signal (grasps)")
      .option("gripper-port", "PORT", "the port whose instrument the forceps CSV saw (needed when the trial has several)")
      .option("gripper-offset-s", "S", "added to the forceps CSV's t_s to put it on the trial's clock", "0")
      .positionals("TRIAL", "tool CSV or JIGSAWS kinematics file", 1, 1);
  args.parse(argv);
  st::analytics::SessionMetricsOptions options;
  options.trajectory.rate_hz = args.get_double("rate");
  options.trajectory.smoothing_cutoff_hz = args.get_double("cutoff");
  if (const std::string why = options.Check(); !why.empty()) throw st::cli::UsageError(why);
  const std::string trial = args.positional()[0];
  auto tracks = st::server::LoadTrialTracks(trial, st::server::ParseTrialFormat(args.get("format")));
  std::optional<std::size_t> gripper_samples;
  if (const auto file = args.get_optional("gripper"))
    gripper_samples = AttachForcepsGripper(tracks, *file, args.get_optional("gripper-port"), args.get_double("gripper-offset-s"));
  std::optional<st::analytics::EegSignals> eeg;
  if (const auto file = args.get_optional("eeg")) eeg = st::server::ReadEegCsv(*file);
  const auto metrics = st::analytics::ComputeSessionMetrics(tracks, options, eeg);
  if (metrics.instruments.empty()) throw std::invalid_argument(trial + ": no instrument with a tip position");
  nlohmann::json out = st::server::ToJson(metrics);
  out["trial"] = trial;
  if (gripper_samples) out["gripper_samples"] = *gripper_samples;
  out["options"] = {{"rate_hz", options.trajectory.rate_hz}, {"smoothing_cutoff_hz", options.trajectory.smoothing_cutoff_hz},
                    {"max_gap_s", options.trajectory.max_gap_s}, {"idle_speed_mm_s", options.metrics.idle_speed_mm_s}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kAnalyze("", "analyze", "dexterity metrics of a trial (tool CSV or JIGSAWS) as JSON", Analyze);

}  // namespace
