// The plotted series of a report, derived from the samples the same way the metrics see them: one
// trajectory per instrument in a port (analytics::TracksFromSamples), resampled and smoothed by
// analytics::BuildTrajectory with the metrics' default options, so that the speed on the plot is the
// speed behind mean_speed_mm_s and peak_speed_mm_s. Series are decimated to a bounded number of points
// for drawing; the peaks of each decimation bucket are kept so that a short spike is not lost.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::server::report {

struct PlotPoint {
  double x = 0, y = 0;
};

struct InstrumentSeries {
  std::string port, code, instrument;
  // Pieces of continuous tracking; a gap in tracking starts a new piece, and plots leave it blank.
  std::vector<std::vector<PlotPoint>> speed_mm_s;   // x = t_s since the session start, y = mm/s
  std::vector<std::vector<PlotPoint>> path_xy_mm;   // x, y of the tip in the room frame (top view)
  double peak_speed_mm_s = 0;
};

struct ReportSeries {
  std::vector<InstrumentSeries> instruments;
  double t0_s = 0, t1_s = 0;  // time span of all series
  bool empty() const { return instruments.empty(); }
};

// max_points: upper bound on the points kept per instrument and series (at least 16).
ReportSeries BuildReportSeries(const std::vector<analytics::InstrumentSample>& samples, int max_points = 1200);

}  // namespace st::server::report
