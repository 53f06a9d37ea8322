// The PDF report, drawn with Cairo on A4 pages: a title block, the score card (score, skill level and
// probabilities, the three things to practise), the metric table with the expert comparison, the plots
// of tip speed over time and of the tip path seen from above, the phases, and the events and alerts.
// Text uses Cairo's toy font API (the system's sans-serif face, embedded by Cairo).
// Thread-safety: pure function; Cairo surfaces are private to the call.
#pragma once
#include <string>

#include "server/report/session_report.h"

namespace st::server::report {

// The PDF file's bytes. Throws std::runtime_error when Cairo fails.
std::string ReportPdf(const SessionReport& report);

}  // namespace st::server::report
