// A session's report as one value, gathered once from the store: what the session was (room and ports,
// or trainee and task), every sample, the stored metrics, score and timeline, the events and alerts, and
// the series the plots draw. The four renderers (report_json.h, report_csv.h, report_html.h,
// report_pdf.h) read only this value, so that every format says the same thing.
// Thread-safety: SessionReport is a plain value; GatherSessionReport is safe from any thread (the Store is).
#pragma once
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "server/report/report_series.h"
#include "server/store/store.h"

namespace st::server::report {

// A phase of the procedure as the live analysis announced it: from its "phase" event to the next one.
struct PhaseSpan {
  std::string name;
  double from_s = 0, to_s = 0;
};

struct SessionReport {
  store::Session session;
  std::optional<store::Room> room;
  std::vector<store::Port> ports;                   // of the room
  std::optional<store::ProcedureType> procedure_type;
  std::optional<store::Trainee> trainee;
  std::map<std::string, store::Instrument> instruments;  // the catalog by marker code
  // Every stored sample, ordered by time then port, with the catalog's instrument name and type filled
  // in where the device sent only a code.
  std::vector<analytics::InstrumentSample> samples;
  std::optional<store::SessionResult> result;  // present once the session has stopped and been analysed
  nlohmann::json metrics, score, timeline;     // the result's JSON documents, null without a result
  std::vector<store::Event> events;
  std::vector<store::Alert> alerts;
  std::vector<PhaseSpan> phases;  // from the "phase" events, in time order
  ReportSeries series;            // speed over time and tip paths, for the plots
  std::string generated_at;       // ISO-8601 UTC

  // "training session 12 · peg_transfer" / "procedure session 3 · cholecystectomy"
  std::string title() const;
  // What the session was for: the task of a training session, the procedure type's name of a procedure.
  std::string subject() const;
  // Seconds from the first to the last sample (0 without samples).
  double duration_s() const;
};

// What to read: the JSON report carries no samples, so it need not read an hour of them.
struct GatherOptions {
  bool samples = true;  // false: samples and series stay empty
};

// The report of one session, or nothing when the store has no such session. Reads only.
std::optional<SessionReport> GatherSessionReport(store::Store& store, store::Id session_id, GatherOptions options = {});

}  // namespace st::server::report
