#include "analytics/timeline/pace_selection.h"

#include <cmath>
#include <stdexcept>

namespace st::analytics {

std::string PaceSelectionOptions::Check() const {
  if (!(step_s > 0)) return "pace selection step_s must be positive";
  return "";
}

namespace {

enum Variant { kPace, kNoPace, kEmpirical, kHalfCorrelated, kCorrelated, kKernel };
const char* const kVariantNames[] = {"pace", "no_pace", "empirical", "half_correlated", "correlated", "kernel"};

void Apply(Variant v, ProcedureModel* m) {
  if (v != kPace) m->procedure_effect_sd = 0.0;
  m->empirical_remaining = v == kEmpirical;
  m->correlation_weight = v == kCorrelated ? 1.0 : v == kHalfCorrelated ? 0.5 : 0.0;
  m->kernel_bandwidth_scale = v == kKernel ? 1.0 : 0.0;
}

std::vector<Variant> Candidates(RemainingMethod method, bool has_pace) {
  std::vector<Variant> out;
  if (has_pace) out.push_back(kPace);
  out.push_back(kNoPace);
  switch (method) {
    case RemainingMethod::kSelect: return out;
    case RemainingMethod::kSelectAll:
      out.insert(out.end(), {kEmpirical, kHalfCorrelated, kCorrelated, kKernel});
      return out;
    case RemainingMethod::kEmpirical: return {kEmpirical};
    case RemainingMethod::kCorrelated: return {kCorrelated};
    case RemainingMethod::kKernel: return {kKernel};
  }
  return out;
}

}  // namespace

ValidatedModel LearnValidatedModel(const std::vector<AnnotatedProcedure>& procs, const std::string& name,
                                   const ModelLearningOptions& learning, const ReplayOptions& replay,
                                   const PaceSelectionOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  ValidatedModel out;
  out.model = LearnProcedureModel(procs, name, learning);
  const auto candidates = Candidates(options.method, out.model.procedure_effect_sd > 0);
  Apply(candidates.front(), &out.model);
  if (procs.size() < 3 || candidates.size() < 2) return out;
  ReplayOptions inner = replay;
  inner.step_s = options.step_s;
  std::vector<double> sum(candidates.size(), 0.0);
  long long seconds = 0;
  for (std::size_t i = 0; i < procs.size(); ++i) {
    std::vector<AnnotatedProcedure> train;
    for (std::size_t j = 0; j < procs.size(); ++j)
      if (j != i) train.push_back(procs[j]);
    const ProcedureModel learned = LearnProcedureModel(train, name, learning);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      ProcedureModel m = learned;
      Apply(candidates[c], &m);
      for (const auto& ann : procs[i].annotations) {
        const ReplayResult r = ReplayAnnotation(m, ann, inner);
        for (double e : r.abs_error_s) sum[c] += e;
        if (c == 0) seconds += static_cast<long long>(r.abs_error_s.size());
      }
    }
  }
  if (seconds == 0) return out;
  out.compared = true;
  std::size_t best = 0;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const double mae = sum[c] / static_cast<double>(seconds);
    out.inner_mae_s[kVariantNames[candidates[c]]] = mae;
    if (candidates[c] == kPace) out.pace_mae_s = mae;
    if (candidates[c] == kNoPace) out.no_pace_mae_s = mae;
    if (mae < sum[best] / static_cast<double>(seconds)) best = c;
  }
  Apply(candidates[best], &out.model);
  out.chosen = kVariantNames[candidates[best]];
  if (candidates.front() == kPace && candidates[best] != kPace)
    out.model.source += "; pace effect dropped (inner leave-one-out)";
  if (candidates[best] != kPace && candidates[best] != kNoPace)
    out.model.source += std::string("; ") + out.chosen + " prediction (inner leave-one-out)";
  return out;
}

}  // namespace st::analytics
