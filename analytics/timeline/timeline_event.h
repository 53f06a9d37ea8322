// What the timeline is made of: instrument events per port, and alerts (anomalies of the procedure's
// course and safety rules on live tips).
// Thread-safety: plain values.
#pragma once
#include <cstdint>
#include <string>

namespace st::analytics {

enum class EventKind { kInsertion, kRemoval, kExchange, kPortIdle, kProcedureStart, kProcedureEnd };
const char* ToString(EventKind kind);  // "insertion", "removal", "exchange", "port_idle", ...

struct TimelineEvent {
  EventKind kind = EventKind::kInsertion;
  std::int64_t t_us = 0;    // when it happened (an insertion: its first frame), since the session start
  std::string port;
  std::string instrument;   // catalog name (or the code when the catalog does not know it)
  std::string type;         // catalog type; "" when unknown
  std::string previous;     // exchange: the instrument that came out
  std::string previous_type;  // exchange: its type
  double confidence = 0.0;  // 0..1: mean sample confidence of the run that confirmed it
};

struct Alert {
  std::int64_t t_us = 0;
  std::string port;        // "" for procedure-wide anomalies
  std::string instrument;  // "" when none
  std::string rule;        // phase_overrun, phase_out_of_order, repeated_exchange, about_to_finish,
                           // procedure_started, procedure_ended, no_fly_zone, idle_instrument, tip_speed
  double value = 0.0;      // the measured figure that broke the rule (seconds, mm/s, mm inside, count)
  std::string detail;      // one human sentence
};

// printf-style one-sentence detail for an alert: fmt takes one %s (a) then one double (x).
std::string AlertText(const char* fmt, const std::string& a, double x);

}  // namespace st::analytics
