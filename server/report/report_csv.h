// The CSV report: one file of titled sections, each a headed CSV table, so that a spreadsheet opens it
// whole and a program can cut it apart. A section starts with a line holding only "[name]"; a blank
// line ends it. Sections, in this order:
//   [session]  key,value                     what the session was (id, kind, room, task, trainee, times)
//   [samples]  the tool CSV of DESIGN.md      frame,t_s,port,code,instrument,insertion_mm,tilt_deg,
//                                             roll_deg,tip_x_mm,tip_y_mm,tip_z_mm,confidence
//              every stored sample, in time then port order; `frame` counts distinct sample times from 0;
//              numbers are written in the shortest form that reads back to the same double (t_s in whole
//              microseconds), so re-analysing the samples gives the stored metrics exactly.
//   [metrics]  scope,name,value,unit          scope "session" (the engine's summary), "port P1 red+blue"
//                                             (one instrument), "bimanual", "occupancy P1" (the built-in
//                                             per-port figures)
//   [score]    name,value                     score, method, cohort, level, probabilities, practice advice
//   [phases]   phase,from_s,to_s
//   [events]   t_s,port,kind,code,detail      detail: the event's JSON
//   [alerts]   t_s,port,rule,value,detail
// Fields holding a comma, a quote or a line break are quoted as RFC 4180 says, except in [samples],
// whose tool CSV has no quoting: there a comma in a name is written as a semicolon.
// Thread-safety: pure functions.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "server/io/tool_csv.h"
#include "server/report/session_report.h"

namespace st::server::report {

std::string ReportCsv(const SessionReport& report);

// The [samples] section of a CSV report, read by the tool CSV importer (server/io/tool_csv.h); errors
// name the line of the whole file. Throws std::invalid_argument when there is no [samples] section.
std::vector<ToolRow> ReadReportCsvSamples(std::istream& in, const std::string& source);

}  // namespace st::server::report
