// smart-trocar eval phases --data DIR [--lengths FILE]: leave-one-procedure-out evaluation of the
// remaining-time prediction on annotated phase tables (Cholec80 CSV, POEM ANVIL). For each procedure, a
// model is learned from all the others (all their annotations), each of the procedure's annotations is
// replayed second by second with its phase changes as the observed events, and the absolute errors of the
// predicted remaining time are pooled over every replayed second; the baseline is the training mean total
// duration minus elapsed, floored at zero. Each fold's model keeps its pace effect only when an inner
// leave-one-out over the fold's training procedures finds that it helps (analytics/timeline/pace_selection.h).
// "ceilings" says how low the error gets with the answers in hand (analytics/timeline/remaining_ceiling.h),
// as ratios to the same leave-one-out baseline.
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analytics/timeline/pace_selection.h"
#include "analytics/timeline/phase_evaluation.h"
#include "analytics/timeline/remaining_ceiling.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/phase_table.h"
#include "server/io/procedure_model_io.h"

namespace {

using nlohmann::json;
namespace an = st::analytics;

int EvalPhases(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval phases --data DIR [--lengths FILE] [--save-model FILE]",
                     "Leave-one-procedure-out remaining-time evaluation on annotated phase tables; prints JSON.");
  args.option("data", "DIR", "folder of phase tables (*.csv) and/or ANVIL files (*.anvil)", std::nullopt, true)
      .option("lengths", "FILE", "video lengths CSV (ID, video_len in frames at 25 fps): the procedure ends at the video end")
      .option("overrun-percentile", "P", "phase overrun percentile", "90")
      .option("finish-lead", "S", "about-to-finish lead, seconds", "900")
      .option("remaining", "METHOD", "remaining-time prediction: select (log-normal sum with or without the pace effect, by inner leave-one-out), select-all (also the empirical, correlated and kernel ones), or one of those forced",
              "select")
      .flag("match-skewness", "summarise the log-normal sum by a shifted log-normal of its skewness too")
      .option("empirical-prior", "W", "weight of the parametric residual in the empirical prediction, procedures", "1")
      .option("origin", "WHERE", "procedure start: first-phase (the first phase start) or video (the video start; the time before the first phase is a lead-in)",
              "first-phase")
      .option("save-model", "FILE", "also write the model learned from every procedure to FILE");
  args.parse(argv);
  std::map<std::string, double> lengths;
  if (const auto f = args.get_optional("lengths")) lengths = st::server::ReadVideoLengths(*f);
  auto procs = st::server::LoadPhaseData(args.get("data"), args.has("lengths") ? &lengths : nullptr);
  const std::string origin = args.get("origin");
  if (origin == "video") {
    for (auto& p : procs)
      for (auto& a : p.annotations) a.start_s = 0.0;
  } else if (origin != "first-phase") {
    throw st::cli::UsageError("--origin must be first-phase or video, not '" + origin + "'");
  }
  an::ReplayOptions options;
  options.anomalies.overrun_percentile = args.get_double("overrun-percentile");
  options.anomalies.finish_lead_s = args.get_double("finish-lead");
  options.remaining.empirical_prior_weight = args.get_double("empirical-prior");
  options.remaining.match_skewness = args.is_set("match-skewness");
  an::PaceSelectionOptions selection;
  const std::string method = args.get("remaining");
  if (method == "select-all") selection.method = an::RemainingMethod::kSelectAll;
  else if (method == "empirical") selection.method = an::RemainingMethod::kEmpirical;
  else if (method == "correlated") selection.method = an::RemainingMethod::kCorrelated;
  else if (method == "kernel") selection.method = an::RemainingMethod::kKernel;
  else if (method != "select") throw st::cli::UsageError("--remaining must be select, select-all, empirical, correlated or kernel, not '" + method + "'");
  const an::LeaveOneOutResult r = an::EvaluateLeaveOneOut(procs, options, {}, selection);
  json starts = json::array();
  for (const auto& s : r.phase_starts)
    starts.push_back({{"phase", s.phase}, {"count", s.count}, {"mae_s", s.mae_s}, {"mean_error_s", s.mean_error_s},
                      {"baseline_mae_s", s.baseline_mae_s}});
  json segments = json::object();
  for (const auto& [name, seg] : r.segments)
    segments[name] = {{"seconds", seg.seconds}, {"mae_s", seg.mae_s}, {"baseline_mae_s", seg.baseline_mae_s}};
  json per_procedure = json::array();
  for (const auto& p : r.per_procedure)
    per_procedure.push_back({{"id", p.id}, {"annotations", p.annotations}, {"duration_s", p.duration_s},
                             {"mae_s", p.mae_s}, {"baseline_mae_s", p.baseline_mae_s}});
  json out;
  out["data"] = args.get("data");
  out["procedures"] = r.procedures;
  out["annotations"] = r.annotations;
  out["seconds"] = r.seconds;
  out["mae_s"] = r.mae_s;
  out["baseline_mae_s"] = r.baseline_mae_s;
  out["ratio"] = r.ratio;
  out["interval"] = options.remaining.interval;
  out["interval_coverage"] = r.interval_coverage;
  out["folds_keeping_pace_effect"] = r.pace_kept;
  out["remaining"] = method;
  out["match_skewness"] = options.remaining.match_skewness;
  out["folds_choosing"] = r.chosen;
  out["phase_start_errors"] = starts;
  out["segment_errors"] = segments;
  out["anomalies"] = r.alert_counts;
  out["per_procedure"] = per_procedure;
  const an::RemainingCeilings c = an::MeasureRemainingCeilings(procs, options, {}, selection);
  auto ratio = [&](double mae) { return r.baseline_mae_s > 0 ? mae / r.baseline_mae_s : 0.0; };
  out["ceilings"] = {
      {"in_sample_model_mae_s", c.in_sample_model_mae_s},
      {"in_sample_model_ratio", ratio(c.in_sample_model_mae_s)},
      {"segment_time_optimum_mae_s", c.segment_time_optimum_mae_s},
      {"segment_time_optimum_ratio", ratio(c.segment_time_optimum_mae_s)},
      {"meaning", "errors with the answers in hand, over the leave-one-out baseline: the model learned from every "
                  "procedure (the replayed one included), and the best prediction of all that depend only on the "
                  "segment and the whole seconds spent in it, fitted to the scored seconds themselves"}};
  out["procedure_span"] = std::string(origin == "video" ? "video start" : "first phase start") + " to " +
                          (args.has("lengths") ? "the video end (--lengths)" : "the end of the last annotated phase");
  std::cout << out.dump(2) << "\n";
  if (const auto f = args.get_optional("save-model")) {
    const auto all = an::LearnValidatedModel(procs, "learned", {}, options, selection);
    st::server::WriteProcedureModel(all.model, *f);
  }
  return 0;
}

const st::cli::RegisterCommand kEvalPhases("eval", "phases", "leave-one-out remaining-time error on phase tables",
                                           EvalPhases);

}  // namespace
