// A procedure model whose pace effect is kept only when it predicts better. The pace effect
// (procedure_model.h) assumes that a procedure whose first phases ran long runs long later; the random-
// effects estimate of its spread says how much the phases co-vary, not whether the early, short phases
// carry that signal for the later ones. In POEM they do not: an unusually long mucosotomy is followed by
// an ordinary tunnel. So the model learned from the procedures is compared with the same model without
// the pace effect by leave-one-procedure-out replay over those procedures only (inner cross-validation:
// an evaluation that calls this on its training procedures never sees its test procedure), and the
// effect is dropped when it does not lower the pooled absolute error of the remaining time.
// Thread-safety: a free function on values.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analytics/timeline/phase_replay.h"

namespace st::analytics {

// Which predictions the selection may choose from. kSelect: the log-normal sum with or without the
// pace effect. kSelectAll: those and the empirical (empirical_remaining.h), correlated (weight 0.5 and
// 1) and kernel (bandwidth scale 1) predictions of remaining_time.h. The single ones force one
// prediction without comparison. On the POEM and Cholec80 tables at hand (10 to 14 procedures) every
// alternative loses to the log-normal sum and kSelectAll's extra choices only add selection noise, so
// kSelect is the default; the others are for data sets with more procedures and for reports.
enum class RemainingMethod { kSelect, kSelectAll, kEmpirical, kCorrelated, kKernel };

struct PaceSelectionOptions {
  // Replay step of the inner comparison, seconds: 10 s resolves the phase changes that matter at a tenth
  // of the cost of the evaluation's 1 s.
  double step_s = 10.0;
  RemainingMethod method = RemainingMethod::kSelect;
  std::string Check() const;
};

struct ValidatedModel {
  ProcedureModel model;
  // Inner leave-one-out errors of the log-normal sum with and without the pace effect; 0 when not
  // compared (pace_mae_s also when the model has no pace effect).
  double pace_mae_s = 0.0, no_pace_mae_s = 0.0;
  std::map<std::string, double> inner_mae_s;  // every compared candidate's error, by name
  std::string chosen;                         // the winning candidate; empty when not compared
  bool compared = false;                      // false with fewer than 3 procedures or one candidate
};

// LearnProcedureModel(procedures, name, learning), then whichever candidate prediction of `method` the
// inner comparison finds best: procedure_effect_sd is set to 0 unless the pace effect wins, and the
// model's empirical_remaining, correlation_weight and kernel_bandwidth_scale say which other one won.
// Throws as LearnProcedureModel does.
ValidatedModel LearnValidatedModel(const std::vector<AnnotatedProcedure>& procedures, const std::string& name,
                                   const ModelLearningOptions& learning = {}, const ReplayOptions& replay = {},
                                   const PaceSelectionOptions& options = {});

}  // namespace st::analytics
