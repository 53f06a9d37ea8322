#include "analytics/timeline/phase_evaluation.h"

#include <cmath>
#include <stdexcept>


namespace st::analytics {

LeaveOneOutResult EvaluateLeaveOneOut(const std::vector<AnnotatedProcedure>& procs, const ReplayOptions& options,
                                      const ModelLearningOptions& learning, const PaceSelectionOptions& selection) {
  if (procs.size() < 2)
    throw std::invalid_argument("leave-one-out needs at least two procedures, found " + std::to_string(procs.size()));
  LeaveOneOutResult out;
  double err = 0, base = 0;
  long long inside = 0;
  std::map<std::string, PhaseStartSummary> starts;
  std::vector<std::string> first_seen;
  for (std::size_t i = 0; i < procs.size(); ++i) {
    std::vector<AnnotatedProcedure> train;
    for (std::size_t j = 0; j < procs.size(); ++j)
      if (j != i) train.push_back(procs[j]);
    const ValidatedModel validated = LearnValidatedModel(train, "without_" + procs[i].id, learning, options, selection);
    ++out.chosen[validated.chosen.empty() ? "not compared" : validated.chosen];
    const ProcedureModel& model = validated.model;
    out.pace_kept += validated.model.procedure_effect_sd > 0;
    ProcedureSummary ps;
    ps.id = procs[i].id;
    ps.annotations = static_cast<int>(procs[i].annotations.size());
    ps.duration_s = ProcedureDuration(procs[i].annotations.at(0));
    long long n = 0;
    for (const auto& ann : procs[i].annotations) {
      const ReplayResult r = ReplayAnnotation(model, ann, options);
      for (std::size_t k = 0; k < r.abs_error_s.size(); ++k) {
        ps.mae_s += r.abs_error_s[k];
        ps.baseline_mae_s += r.baseline_abs_error_s[k];
        auto& seg = out.segments[r.segment[k]];
        ++seg.seconds;
        seg.mae_s += r.abs_error_s[k];
        seg.baseline_mae_s += r.baseline_abs_error_s[k];
      }
      n += static_cast<long long>(r.abs_error_s.size());
      inside += r.inside_interval;
      for (const auto& s : r.phase_starts) {
        auto& a = starts[s.phase];
        if (a.count == 0) first_seen.push_back(s.phase);
        a.phase = s.phase;
        ++a.count;
        a.mae_s += std::abs(s.error_s);
        a.mean_error_s += s.error_s;
        a.baseline_mae_s += std::abs(s.baseline_error_s);
      }
      for (const auto& [rule, c] : r.alert_counts) out.alert_counts[rule] += c;
      ++out.annotations;
    }
    err += ps.mae_s;
    base += ps.baseline_mae_s;
    out.seconds += n;
    ps.mae_s /= static_cast<double>(n);
    ps.baseline_mae_s /= static_cast<double>(n);
    out.per_procedure.push_back(ps);
  }
  out.procedures = static_cast<int>(procs.size());
  out.mae_s = err / static_cast<double>(out.seconds);
  out.baseline_mae_s = base / static_cast<double>(out.seconds);
  out.ratio = base > 0 ? err / base : 0.0;
  out.interval_coverage = static_cast<double>(inside) / static_cast<double>(out.seconds);
  for (auto& [name, seg] : out.segments) {
    seg.mae_s /= static_cast<double>(seg.seconds);
    seg.baseline_mae_s /= static_cast<double>(seg.seconds);
  }
  for (const auto& phase : first_seen) {
    auto s = starts[phase];
    s.mae_s /= s.count;
    s.mean_error_s /= s.count;
    s.baseline_mae_s /= s.count;
    out.phase_starts.push_back(s);
  }
  return out;
}

}  // namespace st::analytics
