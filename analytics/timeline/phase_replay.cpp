#include "analytics/timeline/phase_replay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::analytics {

std::string ReplayOptions::Check() const {
  if (!(step_s > 0)) return "step_s must be positive";
  if (auto e = anomalies.Check(); !e.empty()) return e;
  return remaining.Check();
}

ReplayResult ReplayAnnotation(const ProcedureModel& model, const PhaseAnnotation& annotation,
                              const ReplayOptions& options) {
  if (const auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  const auto segs = Normalise(annotation);
  const double total = segs.back().end_s;
  ReplayResult out;
  AnomalyDetector anomalies(model, options.anomalies);
  auto count = [&](const std::vector<Alert>& alerts) {
    for (const auto& a : alerts) ++out.alert_counts[a.rule];
  };
  TimelineEvent start;
  start.kind = EventKind::kProcedureStart;
  count(anomalies.OnEvent(start));

  TimelinePosition pos;
  std::size_t seg = 0;
  double seg_start = 0;
  auto enter = [&](std::size_t i) {
    const int k = model.PhaseIndex(segs[i].phase);
    if (i > 0 && pos.phase >= 0 && !pos.in_gap) pos.completed.emplace_back(pos.phase, segs[i].start_s - seg_start);
    pos.phase = k;
    pos.in_gap = segs[i].gap;
    if (!segs[i].gap && k >= 0) pos.visited.push_back(k);
    seg_start = segs[i].start_s;
  };
  enter(0);
  for (double t = 0; t <= total; t += options.step_s) {
    bool entered = false;
    while (seg + 1 < segs.size() && t >= segs[seg + 1].start_s) {
      enter(++seg);
      entered = true;
    }
    pos.elapsed_in_segment_s = t - seg_start;
    pos.elapsed_total_s = t;
    const RemainingTime prediction = PredictRemaining(model, pos, options.remaining);
    const double predicted = prediction.median_s;
    const double truth = total - t;
    out.inside_interval += truth >= prediction.low_s && truth <= prediction.high_s;
    const double baseline = std::max(model.mean_total_s - t, 0.0);
    out.abs_error_s.push_back(std::abs(predicted - truth));
    out.baseline_abs_error_s.push_back(std::abs(baseline - truth));
    out.segment.push_back(segs[seg].phase.empty() ? "lead-in" : segs[seg].gap ? segs[seg].phase + " gap" : segs[seg].phase);
    out.in_segment_s.push_back(pos.elapsed_in_segment_s);
    out.true_remaining_s.push_back(truth);
    if ((entered || t == 0) && !segs[seg].gap)
      out.phase_starts.push_back({segs[seg].phase, t, predicted - truth, baseline - truth});
    const auto t_us = static_cast<std::int64_t>(std::llround(t * 1e6));
    if (!pos.in_gap) count(anomalies.OnPhase(t_us, pos.phase, pos.elapsed_in_segment_s, 1.0));
    count(anomalies.OnPrediction(t_us, predicted, t));
  }
  TimelineEvent end;
  end.kind = EventKind::kProcedureEnd;
  end.t_us = static_cast<std::int64_t>(total * 1e6);
  count(anomalies.OnEvent(end));
  return out;
}

}  // namespace st::analytics
