// smart-trocar eval phases --data DIR [--lengths FILE]: leave-one-procedure-out evaluation of the
// remaining-time prediction on annotated phase tables (Cholec80 CSV, POEM ANVIL). For each procedure, a
// model is learned from all the others (all their annotations), each of the procedure's annotations is
// replayed second by second with its phase changes as the observed events, and the absolute errors of the
// predicted remaining time are pooled over every replayed second; the baseline is the training mean total
// duration minus elapsed, floored at zero.
#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analytics/stats/summary.h"
#include "analytics/timeline/phase_replay.h"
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
      .option("save-model", "FILE", "also write the model learned from every procedure to FILE");
  args.parse(argv);
  std::map<std::string, double> lengths;
  if (const auto f = args.get_optional("lengths")) lengths = st::server::ReadVideoLengths(*f);
  const auto procs = st::server::LoadPhaseData(args.get("data"), args.has("lengths") ? &lengths : nullptr);
  if (procs.size() < 2) throw std::invalid_argument("leave-one-out needs at least two procedures, found " +
                                                    std::to_string(procs.size()));
  an::ReplayOptions options;
  options.anomalies.overrun_percentile = args.get_double("overrun-percentile");
  options.anomalies.finish_lead_s = args.get_double("finish-lead");

  double err = 0, base = 0;
  std::size_t seconds = 0, annotations = 0;
  std::map<std::string, std::vector<double>> start_err, start_base;
  std::vector<std::string> phase_order;
  std::map<std::string, int> alerts;
  json per_procedure = json::array();
  for (std::size_t i = 0; i < procs.size(); ++i) {
    std::vector<an::AnnotatedProcedure> train;
    for (std::size_t j = 0; j < procs.size(); ++j)
      if (j != i) train.push_back(procs[j]);
    const an::ProcedureModel model = an::LearnProcedureModel(train, "left_out_" + procs[i].id);
    if (i == 0)
      for (const auto& p : model.phases) phase_order.push_back(p.name);
    double perr = 0, pbase = 0;
    std::size_t pn = 0;
    for (const auto& ann : procs[i].annotations) {
      const an::ReplayResult r = an::ReplayAnnotation(model, ann, options);
      for (std::size_t k = 0; k < r.abs_error_s.size(); ++k) {
        perr += r.abs_error_s[k];
        pbase += r.baseline_abs_error_s[k];
      }
      pn += r.abs_error_s.size();
      for (const auto& s : r.phase_starts) {
        start_err[s.phase].push_back(s.error_s);
        start_base[s.phase].push_back(s.baseline_error_s);
      }
      for (const auto& [rule, n] : r.alert_counts) alerts[rule] += n;
      ++annotations;
    }
    err += perr;
    base += pbase;
    seconds += pn;
    per_procedure.push_back({{"id", procs[i].id}, {"annotations", procs[i].annotations.size()},
                             {"duration_s", an::ProcedureDuration(procs[i].annotations[0])},
                             {"mae_s", perr / static_cast<double>(pn)}, {"baseline_mae_s", pbase / static_cast<double>(pn)}});
  }
  json starts = json::array();
  for (const auto& [phase, errs] : start_err) {
    std::vector<double> abs_e, abs_b;
    for (double e : errs) abs_e.push_back(std::abs(e));
    for (double e : start_base[phase]) abs_b.push_back(std::abs(e));
    starts.push_back({{"phase", phase}, {"count", errs.size()}, {"mae_s", an::Mean(abs_e)},
                      {"mean_error_s", an::Mean(errs)}, {"baseline_mae_s", an::Mean(abs_b)}});
  }
  json out;
  out["data"] = args.get("data");
  out["procedures"] = procs.size();
  out["annotations"] = annotations;
  out["seconds"] = seconds;
  out["mae_s"] = err / static_cast<double>(seconds);
  out["baseline_mae_s"] = base / static_cast<double>(seconds);
  out["ratio"] = err / base;
  out["phase_start_errors"] = starts;
  out["anomalies"] = alerts;
  out["per_procedure"] = per_procedure;
  out["procedure_span"] = args.has("lengths")
                              ? "first phase start to the video end (--lengths)"
                              : "first phase start to the end of the last annotated phase";
  std::cout << out.dump(2) << "\n";
  if (const auto f = args.get_optional("save-model")) {
    auto all = an::LearnProcedureModel(procs, "learned");
    st::server::WriteProcedureModel(all, *f);
  }
  return 0;
}

const st::cli::RegisterCommand kEvalPhases("eval", "phases", "leave-one-out remaining-time error on phase tables",
                                           EvalPhases);

}  // namespace
