// The live entry point for one operating room: feed it instrument samples (or already-debounced
// events) as they arrive and ask it where the procedure stands. It composes the event detector
// (hysteresis), the online phase estimator (HSMM forward filter), the remaining-time predictor, the
// anomaly rules and the safety rules, all strictly causal: nothing it reports at time t depends on
// input after t.
//
// Predictions are refreshed at every instrument event and every prediction_interval_s (60 s) of
// procedure time; the phase filter steps every PhaseEstimatorOptions::step_s.
//
// Thread-safety: NOT thread-safe. Use one ProcedureMonitor per room, fed from one thread or behind the
// caller's mutex; monitors of different rooms share nothing and may run in parallel.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "analytics/timeline/anomaly_rules.h"
#include "analytics/timeline/event_detector.h"
#include "analytics/timeline/phase_estimator.h"
#include "analytics/timeline/procedure_model.h"
#include "analytics/timeline/remaining_time.h"
#include "analytics/timeline/safety_rules.h"

namespace st::analytics {

struct MonitorOptions {
  EventDetectorOptions events;
  PhaseEstimatorOptions phases;
  RemainingTimeOptions remaining;
  AnomalyOptions anomalies;
  SafetyRules safety;
  double prediction_interval_s = 60.0;
  // Phases whose posterior is below this are left out of the remaining-time mixture.
  double min_mixture_weight = 0.01;
  std::string Check() const;
};

struct Prediction {
  std::int64_t t_us = 0;
  int phase = -1;
  std::string phase_name;
  double confidence = 0.0;
  double elapsed_in_phase_s = 0.0;
  double elapsed_total_s = 0.0;
  RemainingTime remaining;
  std::int64_t predicted_end_us = 0, end_low_us = 0, end_high_us = 0;  // session clock
};

struct MonitorUpdate {
  std::vector<TimelineEvent> events;
  std::vector<Alert> alerts;
  std::optional<Prediction> prediction;  // set when the prediction was refreshed
  bool empty() const { return events.empty() && alerts.empty() && !prediction; }
};

class ProcedureMonitor {
 public:
  ProcedureMonitor(ProcedureModel model, MonitorOptions options = {});  // throws std::invalid_argument

  MonitorUpdate Push(const InstrumentSample& sample);
  // An already-debounced insertion (code non-empty) or removal (code "") from an edge device or log.
  MonitorUpdate PushState(const std::string& port, std::int64_t t_us, const std::string& code,
                          const std::string& instrument, const std::string& type, double confidence = 1.0);
  // Procedure time passes without input (call at least every minute for minute updates).
  MonitorUpdate Advance(std::int64_t t_us);
  // End of the session: closes an open procedure.
  MonitorUpdate Finish(std::int64_t t_us);

  bool in_procedure() const { return detector_.in_procedure(); }
  PhaseEstimate phase() const { return estimator_.Estimate(); }
  const std::optional<Prediction>& last_prediction() const { return last_prediction_; }
  const ProcedureModel& model() const { return model_; }

 private:
  void Handle(std::vector<TimelineEvent> events, std::int64_t now_us, MonitorUpdate* update);
  void StepTo(std::int64_t t_us, MonitorUpdate* update);
  void Predict(std::int64_t t_us, MonitorUpdate* update);

  ProcedureModel model_;
  MonitorOptions options_;
  EventDetector detector_;
  PhaseEstimator estimator_;
  AnomalyDetector anomalies_;
  SafetyMonitor safety_;
  std::int64_t start_us_ = 0, next_step_us_ = 0, next_prediction_us_ = 0, step_us_ = 0;
  std::vector<std::string> step_types_;     // types in use at any time during the current step
  std::vector<int> visited_;                // confident phase history
  std::vector<std::pair<int, double>> completed_;
  std::int64_t phase_entered_us_ = 0;
  std::optional<Prediction> last_prediction_;
};

}  // namespace st::analytics
