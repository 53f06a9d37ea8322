// How low the remaining-time error of `eval phases` can go, measured with the answers in hand, so that a
// target the leave-one-out figure misses can be told apart from one that no predictor of the same
// information meets on these procedures.
//
// In-sample model: the model learned (LearnValidatedModel) from every procedure, the replayed one
// included, replayed as in the evaluation. It bounds what better estimates of the same model family's
// laws could give: leave-one-out can only lose against it.
//
// Segment-time optimum: the best of all predictions f(s, e) that depend only on the segment s the
// replay stands in (a phase, or the gap after it) and the whole seconds e spent in it. Over every
// replayed second i of every annotation, the pooled absolute error sum_i |f(s_i, e_i) - r_i| separates
// into one sum per cell (s, e), each minimised by the median of the true remaining times r_i in the
// cell; so the optimum is
//   sum over cells of sum_{i in cell} |r_i - median_cell(r)|  /  number of seconds,
// fitted to the very seconds it is scored on (each left-out procedure's own annotations among them), a
// floor for any such predictor. The replay's predictions also see which phases came before and how long
// they lasted; where they help is what the pace and correlation variants test.
// Thread-safety: a free function on values.
#pragma once
#include <string>
#include <vector>

#include "analytics/timeline/pace_selection.h"

namespace st::analytics {

struct RemainingCeilings {
  long long seconds = 0;                    // replayed seconds pooled
  double in_sample_model_mae_s = 0.0;       // the model learned from every procedure
  double segment_time_optimum_mae_s = 0.0;  // best f(segment, whole seconds in it), in sample
};

// Throws std::invalid_argument without procedures (as LearnProcedureModel does).
RemainingCeilings MeasureRemainingCeilings(const std::vector<AnnotatedProcedure>& procedures,
                                           const ReplayOptions& options = {}, const ModelLearningOptions& learning = {},
                                           const PaceSelectionOptions& selection = {});

// The segment-time optimum of the file comment over replayed seconds given as parallel vectors.
// Throws std::invalid_argument when their sizes differ.
double SegmentTimeOptimumMae(const std::vector<std::string>& segment, const std::vector<double>& in_segment_s,
                             const std::vector<double>& true_remaining_s);

}  // namespace st::analytics
