// What the human-readable reports (HTML and PDF) show, taken out of the report's JSON documents once:
// the title fields, the score card, the metric table in the catalogue's order with the expert comparison
// when a cohort scored the session, and one-line summaries of events and alerts. Both renderers lay out
// these same values, so the HTML and the PDF cannot disagree.
// Thread-safety: pure functions.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "server/report/session_report.h"

namespace st::server::report {

struct Field {
  std::string label, value;
};

// Trainee or room, ports, task or procedure, state, times, duration, samples, generated at.
std::vector<Field> TitleFields(const SessionReport& report);

struct Practice {
  std::string metric;  // catalogue label
  std::string advice;
  double behind_sd = 0;
};

struct ScoreCard {
  std::optional<double> score;   // 0..100
  std::string method;            // "cohort", "basic_time_path", ...
  std::string explanation;       // one sentence on what the number is
  std::string level;             // "novice" / "intermediate" / "expert", empty without a cohort
  std::array<std::optional<double>, 3> probabilities;  // N, I, E
  std::vector<Practice> practice;                      // the three things to practise, at most
  // Why there is no level, when there is none.
  std::string no_level;
};
// Nothing until the session has a stored score.
std::optional<ScoreCard> MakeScoreCard(const SessionReport& report);

struct MetricRow {
  std::string name, label, unit;
  double value = 0;
  std::optional<double> expert_mean, expert_sd, percentile;  // against the cohort's experts
  // The share of the cohort's experts this session did better than, 0..100, for metrics with a
  // direction of skill (percentile, or 100 - percentile when lower is better).
  std::optional<double> ahead_of_experts_pct;
  bool lower_is_better = false, higher_is_better = false;
};
// The engine's session summary in MetricCatalog() order; empty without stored metrics.
std::vector<MetricRow> MetricRows(const SessionReport& report);

// Why there are no metrics when the engine failed on the session ("" otherwise).
std::string MetricsError(const SessionReport& report);

// One instrument's key figures, for the left-hand / right-hand comparison.
struct InstrumentRow {
  std::string label;  // "P1 Maryland grasper (red+blue)"
  double present_time_s = 0, path_length_mm = 0, mean_speed_mm_s = 0, economy_of_motion = 0, idle_time_s = 0,
         submovements = 0;
};
std::vector<InstrumentRow> InstrumentRows(const SessionReport& report);

// Number formatting for the tables: three significant digits at least, no exponent for everyday
// magnitudes ("1234", "12.3", "0.0123").
std::string FormatValue(double v);
// "2026-12-13 17:16:26 UTC" for the store's ISO-8601 UTC times.
std::string FormatWallClock(const std::string& iso);
// "1:02:03.4" style clock time for seconds since the session start.
std::string FormatClock(double t_s);

struct EventLine {
  double t_s = 0;
  std::string port, what, detail;
};
// Events and alerts in time order, an alert's `what` prefixed with "ALERT ".
std::vector<EventLine> EventLines(const SessionReport& report);

}  // namespace st::server::report
