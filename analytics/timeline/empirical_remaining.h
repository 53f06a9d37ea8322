// Empirical remaining time: the learned outcomes of the current phase (procedure_model.h, PhaseOutcome),
// conditioned on the time already spent in it, instead of a sum of independent log-normal phases.
//
// In phase k after e seconds, a learned occurrence o of k with D_o > e is a procedure that stood where
// this one stands; its remaining time was r_o = (D_o - e) + G_o + A_o (a survivor). Occurrences that
// ended before e say nothing about the residual of k, but their futures G_o + A_o still describe what
// follows k. So a prior of weight w0 (in procedures) pairs the parametric residual of k given e
// (log-normal D | D > e at M equally spaced probabilities, residuals q_m) with every outcome's future:
//   P(R <= x) = [ sum_{o: D_o > e} w_o 1{r_o <= x} + w0/(M W) sum_o w_o sum_m 1{q_m + G_o + A_o <= x} ]
//               / [ sum_{o: D_o > e} w_o + w0 ],          W = sum_o w_o.
// In the gap after k the survivors are G_o > e with r_o = (G_o - e) + A_o and the prior pairs the gap's
// residual with A_o. The point prediction is the weighted median (it minimises the absolute error), the
// interval its weighted quantiles. As e grows the survivors thin out and the prior takes over, so a phase
// running past every learned one still gets a residual. The joint outcomes keep the correlations the
// log-normal sum drops (a long gap after a short phase, phases that go together).
// Thread-safety: free functions on values.
#pragma once
#include <optional>

#include "analytics/timeline/remaining_time.h"

namespace st::analytics {

struct EmpiricalRemaining {
  RemainingTime time;
  RemainingMoments moments;
};

// nullopt when the position's phase has no learned outcomes (a hand-written model, or before the first
// phase): use the parametric prediction then.
std::optional<EmpiricalRemaining> PredictRemainingEmpirical(const ProcedureModel& model, const TimelinePosition& position,
                                                            const RemainingTimeOptions& options = {});

}  // namespace st::analytics
