// The one seam between the service and the analytics engine. The service feeds a running session's
// committed samples to a LiveAnalysis (events, phase, predicted end, alerts) and, when the session stops,
// asks the SessionAnalyzer for its final metrics, score and timeline, which it stores. Wiring a new
// analytics implementation in means implementing these two classes; nothing else in server/ changes.
// Thread-safety: a SessionAnalyzer is immutable and thread-safe (start() and finish() may run on many
// threads at once); a LiveAnalysis is not thread-safe, the ingest pipeline serialises calls per session.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::server::analysis {

// What the analyzer knows about a session besides its samples.
struct SessionInfo {
  std::int64_t id = 0;
  std::string kind;                         // "procedure" | "training"
  std::string task;                         // training task name (empty for procedures)
  std::string procedure_type;               // procedure type name (empty for training)
  std::optional<double> expected_duration_s;  // of the procedure type, when known
  struct CatalogEntry {
    std::string name, type;
  };
  std::map<std::string, CatalogEntry> instruments;  // the instrument catalog by marker code
};

struct LiveEvent {
  std::int64_t t_us = 0;
  std::string port;
  std::string kind;  // "insert", "remove", "phase", "gap", ...
  std::string code;  // instrument code for insert/remove
  nlohmann::json detail = nlohmann::json::object();
};

struct LiveAlert {
  std::int64_t t_us = 0;
  std::string port;
  std::string rule;  // "tip_speed", ...
  double value = 0;
  nlohmann::json detail = nlohmann::json::object();
};

struct LiveUpdate {
  std::vector<LiveEvent> events;
  std::vector<LiveAlert> alerts;
  bool empty() const { return events.empty() && alerts.empty(); }
};

class LiveAnalysis {
 public:
  virtual ~LiveAnalysis() = default;
  // Samples of one committed batch of one port, in time order; returns what became known.
  virtual LiveUpdate add(const std::vector<analytics::InstrumentSample>& samples) = 0;
  // The state for the board: at least "phase" (string), "t_s" (latest sample time), "predicted_end_s"
  // (number or null) and "ports" (object port -> current instrument code).
  virtual nlohmann::json status() const = 0;
};

// Final results of a stopped session. metrics/timeline are JSON objects; score has at least "score"
// (number or null) and "method".
struct SessionAnalysis {
  nlohmann::json metrics = nlohmann::json::object();
  nlohmann::json score = nlohmann::json::object();
  nlohmann::json timeline = nlohmann::json::object();
};

class SessionAnalyzer {
 public:
  virtual ~SessionAnalyzer() = default;
  virtual std::unique_ptr<LiveAnalysis> start(const SessionInfo& session) const = 0;
  // samples: every stored sample of the session, ordered by time then port.
  virtual SessionAnalysis finish(const SessionInfo& session,
                                 const std::vector<analytics::InstrumentSample>& samples) const = 0;
};

// The service's analyzer: the analytics engine (engine_analyzer.h) on top of the built-in occupancy
// analysis (basic_analyzer.h).
std::unique_ptr<SessionAnalyzer> MakeDefaultAnalyzer();

}  // namespace st::server::analysis
