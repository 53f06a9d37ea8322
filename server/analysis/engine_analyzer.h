// The SessionAnalyzer of the analytics engine:
// - metrics: analytics::ComputeSessionMetrics (analytics/metrics/session_metrics.h), in the JSON of
//   server/io/metrics_json.h, beside the built-in per-port occupancy figures;
// - score: analytics::ScoreTrial against the cohort of the session's task when the service has one
//   (skill level, probabilities, z-scores, practice advice); "score" is then the expected skill on a
//   0 (novice) .. 100 (expert) scale, 50 P(I) + 100 P(E). Without a cohort the built-in
//   "basic_time_path" score stands, and the answer says that no cohort was available;
// - live and timeline of procedures: analytics::ProcedureMonitor (analytics/timeline/procedure_monitor.h)
//   with the procedure model of the session's type (the cholecystectomy model compiled in by default):
//   instrument events, phase, predicted end with its interval, anomaly and safety alerts. Training
//   sessions keep the built-in occupancy live analysis.
// Thread-safety: EngineSessionAnalyzer is immutable and thread-safe; its LiveAnalysis is not.
#pragma once
#include <map>
#include <optional>
#include <string>

#include "analytics/scoring/cohort.h"
#include "analytics/timeline/procedure_model.h"
#include "server/analysis/basic_analyzer.h"

namespace st::server::analysis {

struct EngineAnalyzerOptions {
  // Procedure models by procedure type name; types without one use `default_model`.
  std::map<std::string, analytics::ProcedureModel> procedure_models;
  std::optional<analytics::ProcedureModel> default_model;  // nothing: the compiled-in cholecystectomy model
  // Cohorts by training task name (cohort.json of `smart-trocar cohort build`).
  std::map<std::string, analytics::Cohort> cohorts;
  BasicAnalyzerOptions basic;
};

class EngineSessionAnalyzer final : public SessionAnalyzer {
 public:
  explicit EngineSessionAnalyzer(EngineAnalyzerOptions options = {});  // throws std::invalid_argument
  std::unique_ptr<LiveAnalysis> start(const SessionInfo& session) const override;
  SessionAnalysis finish(const SessionInfo& session,
                         const std::vector<analytics::InstrumentSample>& samples) const override;

 private:
  const analytics::ProcedureModel& model_for(const SessionInfo& session) const;
  EngineAnalyzerOptions options_;
  analytics::ProcedureModel default_model_;
  BasicSessionAnalyzer basic_;
};

}  // namespace st::server::analysis
