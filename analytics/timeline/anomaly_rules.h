// Anomalies of a procedure's course, the notifications an OR coordinator acts on: procedure started and
// ended, a phase running past its usual duration (a configurable percentile of its duration law), phases
// out of the expected order, one instrument exchanged again and again in a short window (a failing clip
// applier), and the procedure about to finish (configurable lead).
// Each rule fires once per occurrence (an overrun once per phase visit, about-to-finish once).
// Thread-safety: an AnomalyDetector is confined to one thread (one per procedure).
#pragma once
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "analytics/timeline/procedure_model.h"
#include "analytics/timeline/timeline_event.h"

namespace st::analytics {

struct AnomalyOptions {
  // Percentile of a phase's duration law past which it is overrunning. 90: one phase in ten of normal
  // procedures would fire, as coordinators asked for "unusual", not "extreme".
  double overrun_percentile = 90.0;
  // Lead, seconds, of the about-to-finish notice: time to call the next patient and the cleaning team.
  double finish_lead_s = 900.0;
  // About-to-finish needs this much procedure behind it (seconds), so a first-minute guess cannot fire it.
  double finish_min_elapsed_s = 300.0;
  // Repeated exchange: an instrument replaced by one of its own type (a clip applier swapped for another
  // clip applier) this many times within the window. Changing to another instrument type is normal work.
  int exchange_repeats = 3;
  // Types watched: those that fail in use (a clip applier misfiring, blunt scissors, a bipolar fault).
  // Hooks and graspers come out to be cleaned and go back in as routine.
  std::set<std::string> exchange_types = {"clip_applier", "scissors", "bipolar"};
  double exchange_window_s = 300.0;
  // Phase-level rules ignore estimates below this confidence (the online estimator's posterior).
  double min_phase_confidence = 0.6;
  // A phase counts as entered (for order and overrun) once it has been the estimate this long, seconds:
  // the online estimate wavers for a step or two at every transition.
  double min_phase_dwell_s = 60.0;
  std::string Check() const;
};

class AnomalyDetector {
 public:
  AnomalyDetector(const ProcedureModel& model, AnomalyOptions options);  // throws std::invalid_argument

  // Procedure start/end and repeated exchanges.
  std::vector<Alert> OnEvent(const TimelineEvent& event);
  // The current phase (index into the model) with how long it has lasted and the estimate's confidence.
  std::vector<Alert> OnPhase(std::int64_t t_us, int phase, double elapsed_in_phase_s, double confidence);
  // The latest remaining-time prediction (median, seconds) and the time since the procedure start.
  std::vector<Alert> OnPrediction(std::int64_t t_us, double remaining_s, double elapsed_total_s);

  void ResetForNewProcedure();

 private:
  const ProcedureModel* model_;
  AnomalyOptions options_;
  std::vector<double> overrun_limit_s_;
  int current_phase_ = -1;
  int candidate_phase_ = -1;
  std::int64_t candidate_since_us_ = 0;
  int max_phase_ = -1;
  bool overrun_fired_ = false;
  bool finish_fired_ = false;
  bool started_ = false;
  std::map<std::string, std::deque<std::int64_t>> exchanges_;  // type -> times in the window
};

}  // namespace st::analytics
