#include "analytics/timeline/anomaly_rules.h"

#include <stdexcept>

namespace st::analytics {

std::string AnomalyOptions::Check() const {
  if (!(overrun_percentile > 0 && overrun_percentile < 100)) return "overrun_percentile must be in (0, 100)";
  if (!(finish_lead_s > 0)) return "finish_lead_s must be positive";
  if (!(finish_min_elapsed_s >= 0)) return "finish_min_elapsed_s must be >= 0";
  if (exchange_repeats < 2) return "exchange_repeats must be at least 2";
  if (!(exchange_window_s > 0)) return "exchange_window_s must be positive";
  if (!(min_phase_confidence >= 0 && min_phase_confidence <= 1)) return "min_phase_confidence must be in [0, 1]";
  if (!(min_phase_dwell_s >= 0)) return "min_phase_dwell_s must be >= 0";
  return "";
}

AnomalyDetector::AnomalyDetector(const ProcedureModel& model, AnomalyOptions options)
    : model_(&model), options_(options) {
  if (const auto e = options_.Check(); !e.empty()) throw std::invalid_argument(e);
  if (const auto e = model.Check(); !e.empty()) throw std::invalid_argument(e);
  for (const auto& p : model.phases) overrun_limit_s_.push_back(p.duration.Quantile(options_.overrun_percentile / 100));
}

void AnomalyDetector::ResetForNewProcedure() {
  current_phase_ = max_phase_ = candidate_phase_ = -1;
  overrun_fired_ = finish_fired_ = started_ = false;
  exchanges_.clear();
}

std::vector<Alert> AnomalyDetector::OnEvent(const TimelineEvent& e) {
  std::vector<Alert> out;
  if (e.kind == EventKind::kProcedureStart) {
    ResetForNewProcedure();
    started_ = true;
    out.push_back({e.t_us, e.port, e.instrument, "procedure_started", 0.0, "procedure started: first instrument in"});
  } else if (e.kind == EventKind::kProcedureEnd) {
    out.push_back({e.t_us, e.port, e.instrument, "procedure_ended", e.t_us / 1e6, "procedure ended: last instrument out"});
    started_ = false;
  } else if (e.kind == EventKind::kExchange && e.type == e.previous_type && options_.exchange_types.count(e.type)) {
    const std::string key = e.type.empty() ? e.instrument : e.type;
    auto& q = exchanges_[key];
    q.push_back(e.t_us);
    const auto window_us = static_cast<std::int64_t>(options_.exchange_window_s * 1e6);
    while (!q.empty() && q.front() < e.t_us - window_us) q.pop_front();
    if (static_cast<int>(q.size()) >= options_.exchange_repeats) {
      out.push_back({e.t_us, e.port, e.instrument, "repeated_exchange", static_cast<double>(q.size()),
                     AlertText("%s exchanged %.0f times in the window: check the instrument", key, static_cast<double>(q.size()))});
      q.clear();  // fire once per burst
    }
  }
  return out;
}

std::vector<Alert> AnomalyDetector::OnPhase(std::int64_t t_us, int phase, double elapsed_s, double confidence) {
  std::vector<Alert> out;
  if (phase < 0 || phase >= static_cast<int>(model_->phases.size())) return out;
  if (confidence < options_.min_phase_confidence) return out;
  if (phase == current_phase_) candidate_phase_ = -1;
  if (phase != current_phase_) {
    if (phase != candidate_phase_) {
      candidate_phase_ = phase;
      candidate_since_us_ = t_us;
    }
    if (t_us - candidate_since_us_ < static_cast<std::int64_t>(options_.min_phase_dwell_s * 1e6)) return out;
    if (phase < max_phase_)
      out.push_back({t_us, "", "", "phase_out_of_order", static_cast<double>(max_phase_ - phase),
                     AlertText("phase '%s' came after a later phase (%.0f steps back in the expected order)",
                            model_->phases[phase].name, static_cast<double>(max_phase_ - phase))});
    current_phase_ = phase;
    overrun_fired_ = false;
    if (phase > max_phase_) max_phase_ = phase;
  }
  if (!overrun_fired_ && elapsed_s > overrun_limit_s_[phase]) {
    overrun_fired_ = true;
    out.push_back({t_us, "", "", "phase_overrun", elapsed_s,
                   AlertText("phase '%s' has run %.0f s, past its usual duration", model_->phases[phase].name, elapsed_s)});
  }
  return out;
}

std::vector<Alert> AnomalyDetector::OnPrediction(std::int64_t t_us, double remaining_s, double elapsed_total_s) {
  std::vector<Alert> out;
  if (finish_fired_ || elapsed_total_s < options_.finish_min_elapsed_s) return out;
  if (remaining_s <= options_.finish_lead_s) {
    finish_fired_ = true;
    out.push_back({t_us, "", "", "about_to_finish", remaining_s,
                   AlertText("%sprocedure expected to end in %.0f s", "", remaining_s)});
  }
  return out;
}

}  // namespace st::analytics
