// The service's built-in SessionAnalyzer, used until the analytics engine's metrics, scoring and timeline
// models are wired in (session_analyzer.h is the seam). What it computes, all from the samples alone:
// - live: per-port insert/remove events from changes of the instrument code (a change must hold for
//   `debounce_samples` consecutive samples, so one misread frame is not an event), phase "idle" (no
//   instrument in any port) or "operating", predicted end = start + expected duration (or now when over),
//   and a "tip_speed" alert when the tip moves faster than `max_tip_speed_mm_s`;
// - final: per-port time with an instrument, insertions, tip path length and mean speed; the timeline of
//   instrument intervals per port; a score named "basic_time_path" (see BasicAnalyzerOptions).
// Thread-safety: BasicSessionAnalyzer is immutable and thread-safe; its LiveAnalysis is not.
#pragma once
#include <string>

#include "server/analysis/session_analyzer.h"

namespace st::server::analysis {

struct BasicAnalyzerOptions {
  // Consecutive samples a new port state needs before it is an event. 3 at 30 Hz = 100 ms.
  int debounce_samples = 3;
  // Tip speed above which an alert is raised, mm/s. Deliberate laparoscopic motions stay well below 500.
  double max_tip_speed_mm_s = 1500.0;
  // Reference time and path for the basic score, seconds and mm: a session that takes at most this long
  // and moves at most this far scores 100. Placeholders until cohort-based scoring is wired in.
  double reference_time_s = 120.0;
  double reference_path_mm = 3000.0;
  std::string Check() const;
};

class BasicSessionAnalyzer final : public SessionAnalyzer {
 public:
  explicit BasicSessionAnalyzer(BasicAnalyzerOptions options = {});  // throws std::invalid_argument
  std::unique_ptr<LiveAnalysis> start(const SessionInfo& session) const override;
  SessionAnalysis finish(const SessionInfo& session,
                         const std::vector<analytics::InstrumentSample>& samples) const override;

 private:
  BasicAnalyzerOptions options_;
};

}  // namespace st::server::analysis
