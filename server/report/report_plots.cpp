#include "server/report/report_plots.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace st::server::report {

namespace {

constexpr double kTitlePt = 10.5, kLabelPt = 7.5, kLegendPt = 7.5;

struct Axes {
  Box area;                  // the plotting area inside the frame
  double x0, x1, y0, y1;     // data range
  double px(double x) const { return area.x + (x - x0) / (x1 - x0) * area.w; }
  double py(double y) const { return area.bottom() - (y - y0) / (y1 - y0) * area.h; }
};

// Title and legend above the plotting area; returns the y where the area may start.
double Header(cairo_t* cr, const Box& box, const std::string& title, const ReportSeries& series) {
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  DrawText(cr, box.x, box.y + kTitlePt, title, kTitlePt, Align::kLeft, true);
  double x = box.x, y = box.y + kTitlePt + 6 + kLegendPt;
  for (std::size_t i = 0; i < series.instruments.size(); ++i) {
    const std::string label = SeriesLabel(series.instruments[i]);
    const double w = 16 + TextWidth(cr, label, kLegendPt) + 12;
    if (x + w > box.right() && x > box.x) x = box.x, y += kLegendPt + 4;
    SetColour(cr, SeriesColour(i));
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x, y - kLegendPt * 0.35);
    cairo_line_to(cr, x + 12, y - kLegendPt * 0.35);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    DrawText(cr, x + 16, y, label, kLegendPt);
    x += w;
  }
  return y + 8;
}

void Frame(cairo_t* cr, const Axes& a, const std::string& x_label, const std::string& y_label) {
  cairo_set_line_width(cr, 0.4);
  for (double t : NiceTicks(a.x0, a.x1, 8)) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, a.px(t), a.area.y);
    cairo_line_to(cr, a.px(t), a.area.bottom());
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    DrawText(cr, a.px(t), a.area.bottom() + kLabelPt + 3, TickLabel(t), kLabelPt, Align::kCentre);
  }
  for (double t : NiceTicks(a.y0, a.y1, 5)) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, a.area.x, a.py(t));
    cairo_line_to(cr, a.area.right(), a.py(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    DrawText(cr, a.area.x - 4, a.py(t) + kLabelPt * 0.35, TickLabel(t), kLabelPt, Align::kRight);
  }
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, a.area.x, a.area.y, a.area.w, a.area.h);
  cairo_stroke(cr);
  DrawText(cr, a.area.x + a.area.w / 2, a.area.bottom() + 2 * kLabelPt + 7, x_label, kLabelPt, Align::kCentre);
  cairo_save(cr);
  cairo_translate(cr, a.area.x - 34, a.area.y + a.area.h / 2);
  cairo_rotate(cr, -M_PI / 2);
  DrawText(cr, 0, 0, y_label, kLabelPt, Align::kCentre);
  cairo_restore(cr);
}

void Polyline(cairo_t* cr, const Axes& a, const std::vector<PlotPoint>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k == 0) cairo_move_to(cr, a.px(points[k].x), a.py(points[k].y));
    else cairo_line_to(cr, a.px(points[k].x), a.py(points[k].y));
  }
  cairo_stroke(cr);
}

// Curves stay inside the plotting area, drawn with round joins.
void ClipTo(cairo_t* cr, const Box& area, double line_width) {
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  cairo_set_line_width(cr, line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void NoData(cairo_t* cr, const Box& area) {
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  DrawText(cr, area.x + area.w / 2, area.y + area.h / 2, "no tracked tip positions", 9, Align::kCentre);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_stroke(cr);
}

}  // namespace

std::string SeriesLabel(const InstrumentSeries& s) {
  std::string label = s.port + " " + (s.instrument.empty() || s.instrument == s.code ? s.code : s.instrument);
  if (!s.instrument.empty() && s.instrument != s.code) label += " (" + s.code + ")";
  return label;
}

void DrawSpeedPlot(cairo_t* cr, const Box& box, const ReportSeries& series, const std::vector<PhaseSpan>& phases) {
  cairo_save(cr);
  const double top = Header(cr, box, "Tip speed over time", series);
  const Box area{box.x + 42, top, box.w - 50, box.bottom() - top - 28};
  if (series.empty()) {
    NoData(cr, area);
    cairo_restore(cr);
    return;
  }
  double peak = 0;
  for (const auto& s : series.instruments) peak = std::max(peak, s.peak_speed_mm_s);
  const double t1 = series.t1_s > series.t0_s ? series.t1_s : series.t0_s + 1;
  const Axes a{area, series.t0_s, t1, 0.0, std::max(peak * 1.08, 1.0)};
  // Phases as alternating bands behind the curves, named at the top where they are wide enough.
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const double from = std::max(phases[i].from_s, a.x0), to = std::min(phases[i].to_s, a.x1);
    if (to <= from) continue;
    cairo_set_source_rgb(cr, i % 2 ? 0.93 : 0.97, i % 2 ? 0.93 : 0.97, i % 2 ? 0.96 : 0.99);
    cairo_rectangle(cr, a.px(from), area.y, a.px(to) - a.px(from), area.h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.45);
    const std::string name = FitText(cr, phases[i].name, 6.5, a.px(to) - a.px(from) - 4);
    if (!name.empty()) DrawText(cr, a.px(from) + 2, area.y + 8, name, 6.5);
  }
  Frame(cr, a, "time since session start (s)", "speed (mm/s)");
  ClipTo(cr, area, 0.8);
  for (std::size_t i = 0; i < series.instruments.size(); ++i) {
    SetColour(cr, SeriesColour(i), 0.9);
    for (const auto& piece : series.instruments[i].speed_mm_s) Polyline(cr, a, piece);
  }
  cairo_restore(cr);
}

void DrawPathPlot(cairo_t* cr, const Box& box, const ReportSeries& series) {
  cairo_save(cr);
  const double top = Header(cr, box, "Tip path seen from above (room x-y)", series);
  Box area{box.x + 42, top, box.w - 50, box.bottom() - top - 28};
  if (series.empty()) {
    NoData(cr, area);
    cairo_restore(cr);
    return;
  }
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series.instruments)
    for (const auto& piece : s.path_xy_mm)
      for (const auto& p : piece) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  // Equal scale on both axes: widen the shorter data range to the area's aspect.
  double wx = std::max(x1 - x0, 1.0) * 1.08, wy = std::max(y1 - y0, 1.0) * 1.08;
  if (wx / wy > area.w / area.h) wy = wx * area.h / area.w;
  else wx = wy * area.w / area.h;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const Axes a{area, cx - wx / 2, cx + wx / 2, cy - wy / 2, cy + wy / 2};
  Frame(cr, a, "room x (mm)", "room y (mm)");
  ClipTo(cr, area, 0.7);
  for (std::size_t i = 0; i < series.instruments.size(); ++i) {
    const auto& s = series.instruments[i];
    SetColour(cr, SeriesColour(i), 0.85);
    for (const auto& piece : s.path_xy_mm) Polyline(cr, a, piece);
    // Start: open circle; end: filled square.
    const PlotPoint first = s.path_xy_mm.front().front(), last = s.path_xy_mm.back().back();
    SetColour(cr, SeriesColour(i));
    cairo_set_line_width(cr, 1.2);
    cairo_new_sub_path(cr);
    cairo_arc(cr, a.px(first.x), a.py(first.y), 3.2, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_rectangle(cr, a.px(last.x) - 2.8, a.py(last.y) - 2.8, 5.6, 5.6);
    cairo_fill(cr);
    cairo_set_line_width(cr, 0.7);
  }
  cairo_reset_clip(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  DrawText(cr, area.right(), box.bottom() - 2, "\xE2\x97\x8B start   \xE2\x96\xA0 end", kLabelPt, Align::kRight);
  cairo_restore(cr);
}

std::string PlotSvg(const SessionReport& report, Plot plot, double width, double height) {
  std::string out;
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &out, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const Box box{6, 6, width - 12, height - 12};
  if (plot == Plot::kSpeed) DrawSpeedPlot(cr, box, report.series, report.phases);
  else DrawPathPlot(cr, box, report.series);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("cairo svg: ") + cairo_status_to_string(status));
  return out;
}

}  // namespace st::server::report
