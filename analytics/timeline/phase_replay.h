// Replays one annotated procedure second by second with its phase changes as the observed events, and
// measures the remaining-time prediction against the truth and against the naive baseline
// (mean total duration minus elapsed, floored at zero). This is the core of `smart-trocar eval phases`.
// Thread-safety: a free function on values.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analytics/timeline/anomaly_rules.h"
#include "analytics/timeline/remaining_time.h"

namespace st::analytics {

struct PhaseStartError {
  std::string phase;
  double t_s = 0.0;               // since the procedure start
  double error_s = 0.0;           // predicted minus true remaining, at the phase's first second
  double baseline_error_s = 0.0;
};

struct ReplayResult {
  std::vector<double> abs_error_s;           // one per replayed second
  std::vector<double> baseline_abs_error_s;  // idem
  std::vector<std::string> segment;          // idem: the phase, "<phase> gap" in the gap after it, or "lead-in"
  std::vector<double> in_segment_s;          // idem: seconds since that segment began
  std::vector<double> true_remaining_s;      // idem: the annotation's end minus the replayed time
  int inside_interval = 0;                   // seconds whose true remaining time lay in the interval
  std::vector<PhaseStartError> phase_starts;
  std::map<std::string, int> alert_counts;   // rule -> firings
};

struct ReplayOptions {
  // Replayed phases are the annotation itself, not a wavering estimate: no dwell before they count.
  ReplayOptions() { anomalies.min_phase_dwell_s = 0.0; }
  double step_s = 1.0;  // replay step, seconds
  AnomalyOptions anomalies;
  RemainingTimeOptions remaining;
  std::string Check() const;
};

ReplayResult ReplayAnnotation(const ProcedureModel& model, const PhaseAnnotation& annotation,
                              const ReplayOptions& options = {});

}  // namespace st::analytics
