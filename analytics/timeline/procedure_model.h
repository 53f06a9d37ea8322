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

struct PhaseModel {
  std::string name;
  LogNormal duration{5.0, 0.8};  // seconds of work in the phase
  double presence = 1.0;         // fraction of procedures in which the phase occurs
  LogNormal gap{3.0, 1.0};       // unlabelled time after the phase, when there is one
  double gap_presence = 0.0;     // fraction of occurrences followed by such a gap
  // Probability that an instrument of each type is in use during a phase step (types as in the
  // instrument catalog: grasper, hook, clip_applier, scissors, irrigator, bipolar, specimen_bag, ...).
  std::map<std::string, double> signature;
};

struct ProcedureModel {
  std::string name;                // e.g. "laparoscopic_cholecystectomy"
  std::string source;              // where the figures come from, for reports
  std::vector<PhaseModel> phases;  // in the expected order
  // Standard deviation of the per-procedure log pace shared by all its phases (random effect): a
  // procedure whose first phases ran long tends to run long later. 0 = phases independent.
  double procedure_effect_sd = 0.0;
  LogNormal total{7.5, 0.5};       // whole procedure, first instrument in to last out, seconds
  double mean_total_s = 1800.0;    // arithmetic mean of the learned totals (the naive baseline's figure)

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
// annotated procedures; each annotation counts as one sample. Signatures are left empty.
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
