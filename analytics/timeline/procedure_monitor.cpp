#include "analytics/timeline/procedure_monitor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::analytics {

std::string MonitorOptions::Check() const {
  for (auto e : {events.Check(), phases.Check(), remaining.Check(), anomalies.Check(), safety.Check()})
    if (!e.empty()) return e;
  if (!(prediction_interval_s > 0)) return "prediction_interval_s must be positive";
  if (!(min_mixture_weight >= 0 && min_mixture_weight < 1)) return "min_mixture_weight must be in [0, 1)";
  return "";
}

namespace {
const MonitorOptions& Checked(const MonitorOptions& o) {
  if (const auto e = o.Check(); !e.empty()) throw std::invalid_argument(e);
  return o;
}
}  // namespace

ProcedureMonitor::ProcedureMonitor(ProcedureModel model, MonitorOptions options)
    : model_(std::move(model)),
      options_(Checked(options)),
      detector_(options_.events),
      estimator_(model_, options_.phases),
      anomalies_(model_, options_.anomalies),
      safety_(options_.safety),
      step_us_(static_cast<std::int64_t>(options_.phases.step_s * 1e6)) {}

MonitorUpdate ProcedureMonitor::Push(const InstrumentSample& sample) {
  MonitorUpdate u;
  StepTo(sample.t_us, &u);
  Handle(detector_.Push(sample), sample.t_us, &u);
  if (detector_.in_procedure())
    for (auto& a : safety_.Push(sample)) u.alerts.push_back(std::move(a));
  return u;
}

MonitorUpdate ProcedureMonitor::PushState(const std::string& port, std::int64_t t_us, const std::string& code,
                                          const std::string& instrument, const std::string& type, double confidence) {
  MonitorUpdate u;
  StepTo(t_us, &u);
  Handle(detector_.PushState(port, t_us, code, instrument, type, confidence), t_us, &u);
  return u;
}

MonitorUpdate ProcedureMonitor::Advance(std::int64_t t_us) {
  MonitorUpdate u;
  StepTo(t_us, &u);
  Handle(detector_.Advance(t_us), t_us, &u);
  return u;
}

MonitorUpdate ProcedureMonitor::Finish(std::int64_t t_us) {
  MonitorUpdate u;
  StepTo(t_us, &u);
  Handle(detector_.Finish(t_us), t_us, &u);
  return u;
}

void ProcedureMonitor::Handle(std::vector<TimelineEvent> events, std::int64_t now_us, MonitorUpdate* u) {
  bool refresh = false;
  for (auto& e : events) {
    if (e.kind == EventKind::kProcedureStart) {
      estimator_.Reset();
      visited_.clear();
      completed_.clear();
      start_us_ = e.t_us;
      next_step_us_ = e.t_us + step_us_;
      next_prediction_us_ = e.t_us + static_cast<std::int64_t>(options_.prediction_interval_s * 1e6);
      step_types_.clear();
      last_prediction_.reset();
    }
    if (e.kind == EventKind::kInsertion && std::find(step_types_.begin(), step_types_.end(), e.type) == step_types_.end())
      step_types_.push_back(e.type);
    if (e.kind == EventKind::kInsertion || e.kind == EventKind::kRemoval || e.kind == EventKind::kExchange) refresh = true;
    for (auto& a : anomalies_.OnEvent(e)) u->alerts.push_back(std::move(a));
    u->events.push_back(std::move(e));
  }
  if (refresh && detector_.in_procedure()) Predict(now_us, u);
}

void ProcedureMonitor::StepTo(std::int64_t t_us, MonitorUpdate* u) {
  while (detector_.in_procedure() && next_step_us_ <= t_us) {
    const std::int64_t t = next_step_us_;
    // A step with no instrument anywhere may be a pause or the wait after the last one came out: it
    // moves time on in the filter but does not judge the phase (no overrun while the room may be done).
    const bool idle_step = step_types_.empty();
    estimator_.Step(step_types_);
    step_types_ = detector_.TypesInUse();
    next_step_us_ += step_us_;
    const PhaseEstimate est = estimator_.Estimate();
    if (est.confidence >= options_.anomalies.min_phase_confidence &&
        (visited_.empty() || visited_.back() != est.phase)) {
      if (!visited_.empty()) completed_.emplace_back(visited_.back(), (t - phase_entered_us_) / 1e6);
      visited_.push_back(est.phase);
      phase_entered_us_ = t - static_cast<std::int64_t>(est.elapsed_in_phase_s * 1e6);
    }
    if (!idle_step)
      for (auto& a : anomalies_.OnPhase(t, est.phase, est.elapsed_in_phase_s, est.confidence)) u->alerts.push_back(std::move(a));
    if (t >= next_prediction_us_) {
      Predict(t, u);
      while (next_prediction_us_ <= t) next_prediction_us_ += static_cast<std::int64_t>(options_.prediction_interval_s * 1e6);
    }
  }
}

void ProcedureMonitor::Predict(std::int64_t t_us, MonitorUpdate* u) {
  const PhaseEstimate est = estimator_.Estimate();
  const double elapsed_total = (t_us - start_us_) / 1e6;
  RemainingMoments mom;
  if (est.phase < 0) {
    TimelinePosition pos;
    pos.elapsed_total_s = elapsed_total;
    mom = PredictRemainingMoments(model_, pos, options_.remaining);
  } else {
    std::vector<std::pair<double, RemainingMoments>> parts;
    for (int k = 0; k < static_cast<int>(est.posterior.size()); ++k) {
      if (est.posterior[k] < options_.min_mixture_weight && k != est.phase) continue;
      TimelinePosition pos;
      pos.phase = k;
      pos.elapsed_in_segment_s = est.elapsed_s[k];
      pos.elapsed_total_s = elapsed_total;
      pos.visited = visited_;
      if (pos.visited.empty() || pos.visited.back() != k) pos.visited.push_back(k);
      pos.completed = completed_;
      parts.emplace_back(est.posterior[k], PredictRemainingMoments(model_, pos, options_.remaining));
    }
    mom = MixRemaining(parts);
  }
  Prediction p;
  p.t_us = t_us;
  p.phase = est.phase;
  p.phase_name = est.phase >= 0 ? model_.phases[est.phase].name : "";
  p.confidence = est.confidence;
  p.elapsed_in_phase_s = est.elapsed_in_phase_s;
  p.elapsed_total_s = elapsed_total;
  p.remaining = SummariseRemaining(mom, options_.remaining);
  p.predicted_end_us = t_us + static_cast<std::int64_t>(p.remaining.median_s * 1e6);
  p.end_low_us = t_us + static_cast<std::int64_t>(p.remaining.low_s * 1e6);
  p.end_high_us = t_us + static_cast<std::int64_t>(p.remaining.high_s * 1e6);
  for (auto& a : anomalies_.OnPrediction(t_us, p.remaining.median_s, elapsed_total)) u->alerts.push_back(std::move(a));
  last_prediction_ = p;
  u->prediction = p;
}

}  // namespace st::analytics
