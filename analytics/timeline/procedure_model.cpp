#include "analytics/timeline/procedure_model.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace st::analytics {

int ProcedureModel::PhaseIndex(const std::string& phase) const {
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (phases[i].name == phase) return static_cast<int>(i);
  return -1;
}

std::string ProcedureModel::Check() const {
  if (phases.empty()) return "procedure model '" + name + "' has no phases";
  std::set<std::string> names;
  for (const auto& p : phases) {
    if (p.name.empty()) return "a phase of '" + name + "' has no name";
    if (!names.insert(p.name).second) return "phase '" + p.name + "' appears twice in '" + name + "'";
    if (!(p.duration.log_sd > 0) || !std::isfinite(p.duration.log_mean))
      return "phase '" + p.name + "' needs a finite log_mean and a positive log_sd";
    if (!(p.gap.log_sd > 0) || !std::isfinite(p.gap.log_mean)) return "gap after '" + p.name + "' needs a positive log_sd";
    if (!(p.presence > 0 && p.presence <= 1)) return "phase '" + p.name + "' presence must be in (0, 1]";
    if (!(p.gap_presence >= 0 && p.gap_presence <= 1)) return "phase '" + p.name + "' gap_presence must be in [0, 1]";
    for (const auto& [type, prob] : p.signature)
      if (!(prob >= 0 && prob <= 1)) return "phase '" + p.name + "' signature of '" + type + "' must be in [0, 1]";
  }
  if (!(procedure_effect_sd >= 0) || !std::isfinite(procedure_effect_sd)) return "procedure_effect_sd must be >= 0";
  if (!(total.log_sd > 0)) return "total duration needs a positive log_sd";
  if (!(lead_in.log_sd > 0) || !std::isfinite(lead_in.log_mean)) return "lead_in needs a finite log_mean and a positive log_sd";
  if (!(lead_in_presence >= 0 && lead_in_presence <= 1)) return "lead_in_presence must be in [0, 1]";
  if (!(correlation_weight >= 0 && correlation_weight <= 1)) return "correlation_weight must be in [0, 1]";
  if (correlation_weight > 0 && log_correlation.size() != phases.size())
    return "correlation_weight needs a log_correlation of one row per phase";
  for (const auto& row : log_correlation)
    if (row.size() != phases.size()) return "log_correlation must be square, one row and column per phase";
  if (!(mean_total_s > 0)) return "mean_total_s must be positive";
  return "";
}

std::string ModelLearningOptions::Check() const {
  if (!(min_log_sd > 0)) return "min_log_sd must be positive";
  if (!(min_gap_s >= 0)) return "min_gap_s must be >= 0";
  return "";
}

namespace {

// Pairwise weighted correlation of the first-occurrence log durations about the fitted log means,
// scaled by the fitted spreads (floored, hence clamped); pairs seen together in fewer than three
// procedures' worth of annotations stay uncorrelated.
std::vector<std::vector<double>> LogCorrelation(const ProcedureModel& model,
                                                const std::vector<std::vector<std::pair<std::string, double>>>& logs,
                                                const std::vector<double>& weights) {
  const std::size_t n = model.phases.size();
  std::vector<std::vector<double>> sum(n, std::vector<double>(n, 0.0)), w(n, std::vector<double>(n, 0.0));
  for (std::size_t a = 0; a < logs.size(); ++a) {
    std::vector<double> r(n, std::nan(""));
    for (const auto& [phase, l] : logs[a]) {
      const int k = model.PhaseIndex(phase);
      if (k >= 0 && std::isnan(r[k])) r[k] = l - model.phases[k].duration.log_mean;
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (!std::isnan(r[i]) && !std::isnan(r[j])) {
          sum[i][j] += weights[a] * r[i] * r[j];
          w[i][j] += weights[a];
        }
  }
  std::vector<std::vector<double>> out(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    out[i][i] = 1.0;
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || w[i][j] < 3.0) continue;
      const double c = sum[i][j] / w[i][j] / (model.phases[i].duration.log_sd * model.phases[j].duration.log_sd);
      out[i][j] = std::clamp(c, -0.95, 0.95);
    }
  }
  return out;
}

}  // namespace

ProcedureModel LearnProcedureModel(const std::vector<AnnotatedProcedure>& procedures, const std::string& name,
                                   const ModelLearningOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  struct Acc {
    std::vector<double> durations, gaps, relative_starts;
    std::vector<PhaseOutcome> outcomes;
    int occurrences = 0;
  };
  std::map<std::string, Acc> acc;
  std::vector<double> totals, lead_ins;
  std::vector<std::vector<std::pair<std::string, double>>> logs_per_annotation;  // (phase, ln duration)
  std::vector<double> annotation_weight;  // 1 / annotations of its procedure
  for (const auto& proc : procedures)
    for (const auto& ann : proc.annotations) {
      const auto segs = Normalise(ann, options.min_gap_s);
      const double total = segs.back().end_s;
      if (!(total > 0)) continue;
      totals.push_back(total);
      std::map<std::string, int> visits;
      for (const auto& s : segs) visits[s.phase] += !s.gap;
      for (std::size_t i = 0; i < segs.size(); ++i) {
        if (segs[i].gap) continue;
        PhaseOutcome o;
        o.duration_s = segs[i].end_s - segs[i].start_s;
        double end = segs[i].end_s;
        if (i + 1 < segs.size() && segs[i + 1].gap) {
          o.gap_s = segs[i + 1].end_s - segs[i + 1].start_s;
          end = segs[i + 1].end_s;
        }
        o.after_s = std::max(total - end, 0.0);
        o.weight = 1.0 / (static_cast<double>(proc.annotations.size()) * visits[segs[i].phase]);
        acc[segs[i].phase].outcomes.push_back(o);
      }
      std::set<std::string> seen;
      std::vector<std::pair<std::string, double>> logs;
      for (const auto& s : segs) {
        if (s.phase.empty()) {  // the lead-in before the first phase (Normalise)
          lead_ins.push_back(s.end_s - s.start_s);
          continue;
        }
        auto& a = acc[s.phase];
        if (s.gap) {
          a.gaps.push_back(s.end_s - s.start_s);
          continue;
        }
        a.durations.push_back(s.end_s - s.start_s);
        a.relative_starts.push_back(s.start_s / total);
        if (seen.insert(s.phase).second) ++a.occurrences;
        logs.emplace_back(s.phase, std::log(std::max(s.end_s - s.start_s, 1.0)));
      }
      logs_per_annotation.push_back(std::move(logs));
      annotation_weight.push_back(1.0 / static_cast<double>(proc.annotations.size()));
    }
  if (totals.empty()) throw std::invalid_argument("no annotated procedure to learn '" + name + "' from");

  ProcedureModel model;
  model.name = name;
  model.source = "learned from " + std::to_string(procedures.size()) + " procedures, " +
                 std::to_string(totals.size()) + " annotations";
  const double n_ann = static_cast<double>(totals.size());
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [phase, a] : acc) {
    if (a.durations.empty()) continue;
    double mean_rel = 0;
    for (double r : a.relative_starts) mean_rel += r;
    order.emplace_back(mean_rel / static_cast<double>(a.relative_starts.size()), phase);
  }
  std::sort(order.begin(), order.end());
  for (const auto& [rel, phase] : order) {
    const auto& a = acc[phase];
    PhaseModel p;
    p.name = phase;
    p.duration = LogNormal::Fit(a.durations, options.min_log_sd);
    p.presence = std::min(1.0, a.occurrences / n_ann);
    p.gap_presence = std::min(1.0, static_cast<double>(a.gaps.size()) / static_cast<double>(a.durations.size()));
    if (!a.gaps.empty()) p.gap = LogNormal::Fit(a.gaps, options.min_log_sd);
    p.outcomes = a.outcomes;
    model.phases.push_back(std::move(p));
  }
  // Pace effect by one-way random-effects ANOVA on log durations: between-procedure variance of the mean
  // log residual minus the part the within-procedure scatter explains.
  std::vector<double> means;
  double within = 0, nbar = 0;
  int within_n = 0;
  for (const auto& logs : logs_per_annotation) {
    if (logs.empty()) continue;
    std::vector<double> r;
    for (const auto& [phase, l] : logs) r.push_back(l - model.phases[model.PhaseIndex(phase)].duration.log_mean);
    double m = 0;
    for (double x : r) m += x;
    m /= static_cast<double>(r.size());
    means.push_back(m);
    nbar += static_cast<double>(r.size());
    if (r.size() > 1) {
      double ss = 0;
      for (double x : r) ss += (x - m) * (x - m);
      within += ss / static_cast<double>(r.size() - 1);
      ++within_n;
    }
  }
  if (means.size() > 2 && within_n > 0) {
    nbar /= static_cast<double>(means.size());
    double mm = 0;
    for (double m : means) mm += m;
    mm /= static_cast<double>(means.size());
    double between = 0;
    for (double m : means) between += (m - mm) * (m - mm);
    between /= static_cast<double>(means.size() - 1);
    model.procedure_effect_sd = std::sqrt(std::max(between - within / within_n / nbar, 0.0));
  }
  model.log_correlation = LogCorrelation(model, logs_per_annotation, annotation_weight);
  model.total = LogNormal::Fit(totals, options.min_log_sd);
  if (!lead_ins.empty()) {
    model.lead_in = LogNormal::Fit(lead_ins, options.min_log_sd);
    model.lead_in_presence = std::min(1.0, static_cast<double>(lead_ins.size()) / n_ann);
  }
  double sum = 0;
  for (double t : totals) sum += t;
  model.mean_total_s = sum / n_ann;
  return model;
}

void LearnSignatures(const std::vector<LabelledStep>& steps, ProcedureModel* model) {
  if (model == nullptr) throw std::invalid_argument("LearnSignatures needs a model");
  std::map<std::string, std::map<std::string, double>> counts;
  std::map<std::string, double> totals;
  std::set<std::string> all_types;
  for (const auto& s : steps) {
    if (model->PhaseIndex(s.phase) < 0) throw std::invalid_argument("labelled step of unknown phase '" + s.phase + "'");
    totals[s.phase] += 1;
    std::set<std::string> uniq(s.types.begin(), s.types.end());
    for (const auto& t : uniq) {
      counts[s.phase][t] += 1;
      all_types.insert(t);
    }
  }
  for (auto& p : model->phases) {
    const double n = totals[p.name];
    if (n == 0) continue;
    p.signature.clear();
    for (const auto& t : all_types) p.signature[t] = (counts[p.name][t] + 0.5) / (n + 1.0);
  }
}

}  // namespace st::analytics
