// Leave-one-procedure-out evaluation of the remaining-time prediction, the figures of
// `smart-trocar eval phases`: for each procedure, a model is learned from all the others (all their
// annotations; LearnValidatedModel, whose pace-effect check replays only those others), and each of its annotations is replayed second by second (phase_replay.h). Errors are
// pooled over every replayed second of every annotation of every procedure.
// Thread-safety: a free function on values.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analytics/timeline/pace_selection.h"

namespace st::analytics {

struct PhaseStartSummary {
  std::string phase;
  int count = 0;
  double mae_s = 0.0, mean_error_s = 0.0, baseline_mae_s = 0.0;
};

struct SegmentSummary {
  long long seconds = 0;
  double mae_s = 0.0, baseline_mae_s = 0.0;
};

struct ProcedureSummary {
  std::string id;
  int annotations = 0;
  double duration_s = 0.0;  // of its first annotation
  double mae_s = 0.0, baseline_mae_s = 0.0;
};

struct LeaveOneOutResult {
  int procedures = 0, annotations = 0;
  long long seconds = 0;
  double mae_s = 0.0, baseline_mae_s = 0.0, ratio = 0.0;
  double interval_coverage = 0.0;  // fraction of seconds whose truth lay in the predicted interval
  int pace_kept = 0;               // folds whose model kept its pace effect (pace_selection.h)
  std::map<std::string, int> chosen;  // folds per winning candidate of the inner comparison
  std::vector<PhaseStartSummary> phase_starts;
  std::map<std::string, SegmentSummary> segments;  // errors over the seconds spent in each phase or gap
  std::map<std::string, int> alert_counts;
  std::vector<ProcedureSummary> per_procedure;
};

// Throws std::invalid_argument with fewer than two procedures.
LeaveOneOutResult EvaluateLeaveOneOut(const std::vector<AnnotatedProcedure>& procedures,
                                      const ReplayOptions& options = {}, const ModelLearningOptions& learning = {},
                                      const PaceSelectionOptions& selection = {});

}  // namespace st::analytics
