// Instrument events from per-port instrument samples, with hysteresis: a port's state (empty, or the
// instrument with a given code) changes only after the new state was seen on min_frames consecutive
// samples spanning at least min_duration_s, so one bad frame never makes an insertion or a removal.
// Samples below min_confidence count for neither state. An event carries the time of the first frame of
// the run that confirmed it (it is emitted when confirmed, so with a short delay, never before).
// Exchange: an insertion into a port less than exchange_window_s after a removal from it (the same
// instrument coming back counts: a reloaded or replaced clip applier). Port idle: a port empty for
// idle_after_s. Procedure start: the first insertion (or the first after an end). Procedure end: the
// last removal, once every port has been empty for end_after_s (or at Finish()).
// Thread-safety: an EventDetector is confined to one thread (one per room).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "analytics/timeline/timeline_event.h"

namespace st::analytics {

struct EventDetectorOptions {
  // Consecutive samples a new port state needs. 3 at 30 fps = 0.1 s: longer than a dropped or
  // mis-decoded frame, far shorter than any real instrument use.
  int min_frames = 3;
  // And the time they must span, seconds (guards low frame rates and bursts of duplicates).
  double min_duration_s = 0.05;
  // Samples below this confidence are ignored (the marker was not read reliably).
  double min_confidence = 0.3;
  double exchange_window_s = 60.0;
  double idle_after_s = 120.0;
  // All ports empty this long ends the procedure. 10 min: closure and dressing take no instruments,
  // but a between-phase pause of this length is rare.
  double end_after_s = 600.0;
  std::string Check() const;
};

class EventDetector {
 public:
  explicit EventDetector(EventDetectorOptions options = {});  // throws std::invalid_argument

  // Samples of one port must come in time order; ports may interleave.
  std::vector<TimelineEvent> Push(const InstrumentSample& sample);
  // A port state change that was already debounced elsewhere (an edge device, a replayed event log):
  // code "" empties the port. Applied at once, without hysteresis.
  std::vector<TimelineEvent> PushState(const std::string& port, std::int64_t t_us, const std::string& code,
                                       const std::string& instrument, const std::string& type, double confidence);
  // Time passes without samples: idle and end checks.
  std::vector<TimelineEvent> Advance(std::int64_t t_us);
  // End of the stream: closes an open procedure at its last removal (or at t_us if instruments remain).
  std::vector<TimelineEvent> Finish(std::int64_t t_us);

  bool in_procedure() const { return in_procedure_; }
  // Instrument types currently confirmed in each port ("" entries omitted).
  std::vector<std::string> TypesInUse() const;

 private:
  struct Port {
    std::string code, instrument, type;  // confirmed state; code "" = empty
    std::string cand_code, cand_instrument, cand_type;
    std::int64_t cand_start_us = 0, cand_last_us = 0;
    int cand_count = 0;
    double cand_conf_sum = 0;
    bool has_candidate = false;
    bool ever_used = false, idle_reported = false;
    std::int64_t removed_us = 0;
    std::string removed_instrument, removed_type;
  };
  void Confirm(const std::string& name, Port& port, std::vector<TimelineEvent>* out);
  void CheckIdle(std::int64_t t_us, std::vector<TimelineEvent>* out);

  EventDetectorOptions options_;
  std::map<std::string, Port> ports_;
  bool in_procedure_ = false;
  std::int64_t last_removal_us_ = 0;
  std::int64_t last_t_us_ = 0;
};

}  // namespace st::analytics
