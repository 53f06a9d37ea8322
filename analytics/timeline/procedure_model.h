// A procedure model as data: the phases of one procedure type in their expected order, how long each
// lasts (and the unlabelled gap after it), how often it occurs at all, which instrument types are in
// use during it, and how much a whole procedure runs uniformly slow or fast. A hospital adds its own
// procedure by writing one JSON file (server/io/procedure_model_io.h); models are also learned here from
// annotated phase tables and from labelled past sessions.
// Thread-safety: plain values; const use from any thread.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analytics/timeline/log_normal.h"
#include "analytics/timeline/phase_annotation.h"

namespace st::analytics {

// What followed one occurrence of a phase in one learned annotation: the empirical remaining-time
// prediction (empirical_remaining.h) conditions these on the time already spent.
struct PhaseOutcome {
  double duration_s = 0.0;  // of the phase occurrence
  double gap_s = 0.0;       // unlabelled time right after it (0 when none)
  double after_s = 0.0;     // from the end of that gap to the procedure end
  double weight = 1.0;      // 1 / (annotations of its procedure x occurrences in the annotation)
};

struct PhaseModel {
  std::string name;
  LogNormal duration{5.0, 0.8};  // seconds of work in the phase
  double presence = 1.0;         // fraction of procedures in which the phase occurs
  LogNormal gap{3.0, 1.0};       // unlabelled time after the phase, when there is one
  double gap_presence = 0.0;     // fraction of occurrences followed by such a gap
  // Probability that an instrument of each type is in use during a phase step (types as in the
  // instrument catalog: grasper, hook, clip_applier, scissors, irrigator, bipolar, specimen_bag, ...).
  std::map<std::string, double> signature;
  // Every learned occurrence; empty in a model written by hand (then only the parametric laws serve).
  std::vector<PhaseOutcome> outcomes;
};

struct ProcedureModel {
  std::string name;                // e.g. "laparoscopic_cholecystectomy"
  std::string source;              // where the figures come from, for reports
  std::vector<PhaseModel> phases;  // in the expected order
  // Standard deviation of the per-procedure log pace shared by all its phases (random effect): a
  // procedure whose first phases ran long tends to run long later. 0 = phases independent.
  double procedure_effect_sd = 0.0;
  LogNormal total{7.5, 0.5};       // whole procedure, first instrument in to last out, seconds
  // Time from the procedure start to the first phase, when annotations start the procedure before it
  // (PhaseAnnotation::start_s): a lead-in law and the fraction of procedures that have one (0 = none).
  LogNormal lead_in{6.0, 1.0};
  double lead_in_presence = 0.0;
  double mean_total_s = 1800.0;    // arithmetic mean of the learned totals (the naive baseline's figure)
  // Correlation of the log durations of phases i and j (first occurrences, per procedure), estimated
  // pairwise from the procedures having both; empty when not learned. Used, scaled by
  // correlation_weight in [0, 1] (0 = phases independent), to condition the phases still to come on
  // the completed ones (remaining_time.h); the weight is set by LearnValidatedModel.
  std::vector<std::vector<double>> log_correlation;
  double correlation_weight = 0.0;
  // Duration laws as log-normal kernel mixtures over the phase outcomes, bandwidth this times
  // Silverman's (remaining_time.cpp); 0 = the fitted log-normals. Set by LearnValidatedModel.
  double kernel_bandwidth_scale = 0.0;
  // Predict the remaining time from the phase outcomes (empirical_remaining.h) instead of the log-normal
  // sum; set by LearnValidatedModel when an inner leave-one-out finds it better. Needs outcomes.
  bool empirical_remaining = false;

  int PhaseIndex(const std::string& phase) const;  // -1 when absent
  std::string Check() const;                       // empty when usable, else what is wrong
};

struct ModelLearningOptions {
  // Floor of every log-duration spread: ten procedures understate the spread of the hundredth.
  double min_log_sd = 0.15;
  // Gaps shorter than this (seconds) are annotation jitter, not gaps.
  double min_gap_s = 1.0;
  std::string Check() const;
};

// Learns phases, order (by mean relative start), durations, presence, gaps and the pace effect from
// annotated procedures; each annotation counts as one sample. Records every phase occurrence's
// outcome (each procedure weighs one in total). Signatures are left empty.
// Throws std::invalid_argument when there is nothing to learn from.
ProcedureModel LearnProcedureModel(const std::vector<AnnotatedProcedure>& procedures, const std::string& name,
                                   const ModelLearningOptions& options = {});

// One step of a labelled past session: the phase it was in and the instrument types in use.
struct LabelledStep {
  std::string phase;
  std::vector<std::string> types;
};

// Sets each phase's signature to the (Laplace-smoothed) frequency of each type over its labelled steps.
// Types never seen keep no entry (the estimator gives them a small floor probability).
void LearnSignatures(const std::vector<LabelledStep>& steps, ProcedureModel* model);

}  // namespace st::analytics
