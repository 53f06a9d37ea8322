#include "analytics/timeline/event_detector.h"

#include <algorithm>
#include <stdexcept>

namespace st::analytics {

std::string EventDetectorOptions::Check() const {
  if (min_frames < 1) return "min_frames must be at least 1";
  if (!(min_duration_s >= 0)) return "min_duration_s must be >= 0";
  if (!(min_confidence >= 0 && min_confidence <= 1)) return "min_confidence must be in [0, 1]";
  if (!(exchange_window_s > 0)) return "exchange_window_s must be positive";
  if (!(idle_after_s > 0)) return "idle_after_s must be positive";
  if (!(end_after_s > 0)) return "end_after_s must be positive";
  return "";
}

EventDetector::EventDetector(EventDetectorOptions options) : options_(options) {
  if (const auto e = options_.Check(); !e.empty()) throw std::invalid_argument(e);
}

namespace {
std::int64_t Us(double s) { return static_cast<std::int64_t>(s * 1e6); }
}  // namespace

std::vector<std::string> EventDetector::TypesInUse() const {
  std::vector<std::string> out;
  for (const auto& [name, p] : ports_)
    if (!p.code.empty()) out.push_back(p.type.empty() ? "other" : p.type);
  return out;
}

void EventDetector::Confirm(const std::string& name, Port& p, std::vector<TimelineEvent>* out) {
  const std::int64_t t = p.cand_start_us;
  const double conf = p.cand_count > 0 ? p.cand_conf_sum / p.cand_count : 0.0;
  if (!p.code.empty()) {
    out->push_back({EventKind::kRemoval, t, name, p.instrument, p.type, "", "", conf});
    p.removed_us = t;
    p.removed_instrument = p.instrument;
    p.removed_type = p.type;
    last_removal_us_ = std::max(last_removal_us_, t);
    p.idle_reported = false;
  }
  p.code = p.cand_code;
  p.instrument = p.cand_instrument;
  p.type = p.cand_type;
  if (!p.code.empty()) {
    if (!in_procedure_) {
      in_procedure_ = true;
      out->push_back({EventKind::kProcedureStart, t, name, p.instrument, p.type, "", "", conf});
    }
    out->push_back({EventKind::kInsertion, t, name, p.instrument, p.type, "", "", conf});
    if (p.ever_used && t - p.removed_us <= Us(options_.exchange_window_s))
      out->push_back({EventKind::kExchange, t, name, p.instrument, p.type, p.removed_instrument, p.removed_type, conf});
    p.ever_used = true;
  }
  p.has_candidate = false;
}

void EventDetector::CheckIdle(std::int64_t t_us, std::vector<TimelineEvent>* out) {
  if (!in_procedure_) return;
  bool all_empty = true;
  for (auto& [name, p] : ports_) {
    if (!p.code.empty()) {
      all_empty = false;
      continue;
    }
    if (p.ever_used && !p.idle_reported && t_us - p.removed_us >= Us(options_.idle_after_s)) {
      p.idle_reported = true;
      out->push_back({EventKind::kPortIdle, p.removed_us + Us(options_.idle_after_s), name, "", "",
                      p.removed_instrument, p.removed_type, 1.0});
    }
  }
  if (all_empty && t_us - last_removal_us_ >= Us(options_.end_after_s)) {
    in_procedure_ = false;
    out->push_back({EventKind::kProcedureEnd, last_removal_us_, "", "", "", "", "", 1.0});
    for (auto& [name, p] : ports_) p.ever_used = false;
  }
}

std::vector<TimelineEvent> EventDetector::Push(const InstrumentSample& s) {
  std::vector<TimelineEvent> out;
  Port& p = ports_[s.port];
  last_t_us_ = std::max(last_t_us_, s.t_us);
  const bool reliable = !s.present() || s.confidence >= options_.min_confidence;
  if (reliable) {
    if (s.code == p.code) {
      p.has_candidate = false;
    } else {
      if (!p.has_candidate || p.cand_code != s.code) {
        p.has_candidate = true;
        p.cand_code = s.code;
        p.cand_instrument = s.instrument.empty() ? s.code : s.instrument;
        p.cand_type = s.type;
        p.cand_start_us = s.t_us;
        p.cand_count = 0;
        p.cand_conf_sum = 0;
      }
      ++p.cand_count;
      p.cand_conf_sum += s.present() ? s.confidence : 1.0;
      p.cand_last_us = s.t_us;
      if (p.cand_count >= options_.min_frames && s.t_us - p.cand_start_us >= Us(options_.min_duration_s))
        Confirm(s.port, p, &out);
    }
  }
  CheckIdle(s.t_us, &out);
  return out;
}

std::vector<TimelineEvent> EventDetector::PushState(const std::string& port, std::int64_t t_us,
                                                    const std::string& code, const std::string& instrument,
                                                    const std::string& type, double confidence) {
  std::vector<TimelineEvent> out;
  Port& p = ports_[port];
  last_t_us_ = std::max(last_t_us_, t_us);
  if (code != p.code) {
    p.cand_code = code;
    p.cand_instrument = instrument.empty() ? code : instrument;
    p.cand_type = type;
    p.cand_start_us = p.cand_last_us = t_us;
    p.cand_count = 1;
    p.cand_conf_sum = confidence;
    Confirm(port, p, &out);
  }
  CheckIdle(t_us, &out);
  return out;
}

std::vector<TimelineEvent> EventDetector::Advance(std::int64_t t_us) {
  std::vector<TimelineEvent> out;
  last_t_us_ = std::max(last_t_us_, t_us);
  CheckIdle(t_us, &out);
  return out;
}

std::vector<TimelineEvent> EventDetector::Finish(std::int64_t t_us) {
  std::vector<TimelineEvent> out;
  if (!in_procedure_) return out;
  bool any = false;
  for (auto& [name, p] : ports_)
    if (!p.code.empty()) {
      any = true;
      out.push_back({EventKind::kRemoval, t_us, name, p.instrument, p.type, "", "", 1.0});
      p.code.clear();
      p.has_candidate = false;
    }
  in_procedure_ = false;
  out.push_back({EventKind::kProcedureEnd, any ? t_us : last_removal_us_, "", "", "", "", "", 1.0});
  for (auto& [name, p] : ports_) p.ever_used = false;
  return out;
}

}  // namespace st::analytics
