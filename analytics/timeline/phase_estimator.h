// Online, strictly causal phase estimation: a forward filter of an explicit-duration hidden semi-Markov
// model over (phase k, time in phase d), observations = the instrument types in use in each step.
//
//   state (k, d), d = 0..D_k-1 steps of step_s seconds; phase duration law L_k = duration (+ gap after,
//   moment-matched) from the procedure model; hazard h_k(d) = P(L_k in bin d | L_k >= bin d); the last
//   bin keeps its hazard (geometric tail).
//   predict:  a'(j, 0)   = sum_k [sum_d a(k, d) h_k(d)] A[k][j]
//             a'(k, d+1) = a(k, d) (1 - h_k(d))       (the last bin also feeds itself)
//   update:   a(k, d)   ∝ a'(k, d) prod_types p_k(t)^x_t (1 - p_k(t))^(1 - x_t)
//   A[k][j], j > k: the next present phase, presence_j prod_{k<i<j} (1 - presence_i), scaled by
//   1 - backward_probability; the rest spread over earlier phases (out-of-order procedures stay
//   trackable). The estimate at time t uses observations up to t only.
// Thread-safety: a PhaseEstimator is confined to one thread (one per procedure); Estimate() is const.
#pragma once
#include <string>
#include <vector>

#include "analytics/timeline/procedure_model.h"

namespace st::analytics {

struct PhaseEstimatorOptions {
  // Filter step, seconds. 10 s: instruments change on that scale and a 2-hour phase needs 720 bins.
  double step_s = 10.0;
  // Longest phase time represented exactly, seconds; beyond, the last bin's hazard holds.
  double max_phase_s = 7200.0;
  // Probability given to a type the phase's signature does not list (a stray instrument).
  double unlisted_type_probability = 0.03;
  // Signature probabilities are clipped into [floor, 1 - floor] so no single step can veto a phase.
  double probability_floor = 0.02;
  // Exponent on each step's emission likelihood. Successive steps are not independent (a pause in hook
  // use spans several), so full-weight evidence would make a 30 s pause look like a phase change.
  double emission_weight = 0.5;
  // A step with no instrument in any port is a pause, possible in every phase; false makes it carry no
  // evidence (only time passes), so the wait after the last instrument is out cannot pull the estimate
  // back to the phase with the sparsest signature.
  bool empty_step_informative = false;
  // Probability of leaving a phase for an earlier one rather than a later one.
  double backward_probability = 0.0001;
  std::string Check() const;
};

struct PhaseEstimate {
  int phase = -1;               // most probable phase; -1 before the first step
  double confidence = 0.0;      // its posterior probability
  double elapsed_in_phase_s = 0.0;  // expected time already spent in it
  std::vector<double> posterior;    // per phase
  std::vector<double> elapsed_s;    // expected time in phase, per phase (given that phase)
};

class PhaseEstimator {
 public:
  PhaseEstimator(const ProcedureModel& model, PhaseEstimatorOptions options);  // throws std::invalid_argument

  // One step of step_s seconds during which these instrument types were in use (duplicates ignored).
  void Step(const std::vector<std::string>& types_in_use);
  PhaseEstimate Estimate() const;
  void Reset();
  int steps() const { return steps_; }
  const PhaseEstimatorOptions& options() const { return options_; }

 private:
  double Emission(int phase, const std::vector<std::string>& types) const;

  const ProcedureModel* model_;
  PhaseEstimatorOptions options_;
  std::vector<std::vector<double>> hazard_;      // [k][d]
  std::vector<std::vector<double>> transition_;  // [k][j]
  std::vector<double> initial_;
  std::vector<std::vector<double>> alpha_;       // [k][d]
  // alpha_[k][d] is zero for d >= live_[k]: time in phase cannot exceed time since the start, and
  // mass below 1e-14 is dropped, so a step costs what the live states cost, not the whole table.
  std::vector<std::size_t> live_;
  int steps_ = 0;
};

}  // namespace st::analytics
