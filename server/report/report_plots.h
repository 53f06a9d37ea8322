// The report's two plots, drawn with Cairo into a box of any Cairo surface (a PDF page, an SVG for the
// HTML report): the tip speed of each instrument over the session, with the procedure's phases as bands,
// and the tip path seen from above (room x-y plane, equal scale on both axes, start and end marked).
// One colour per instrument, in the order of ReportSeries::instruments, with a legend.
// Thread-safety: free functions on caller-owned Cairo objects; safe from any thread.
#pragma once
#include <cairo.h>

#include <string>
#include <vector>

#include "server/report/report_draw.h"
#include "server/report/session_report.h"

namespace st::server::report {

void DrawSpeedPlot(cairo_t* cr, const Box& box, const ReportSeries& series, const std::vector<PhaseSpan>& phases);
void DrawPathPlot(cairo_t* cr, const Box& box, const ReportSeries& series);

// The legend label of an instrument: "P1 Maryland grasper (red+blue)".
std::string SeriesLabel(const InstrumentSeries& s);

enum class Plot { kSpeed, kPath };
// The plot as a standalone SVG document of width x height pixels.
std::string PlotSvg(const SessionReport& report, Plot plot, double width, double height);

}  // namespace st::server::report
