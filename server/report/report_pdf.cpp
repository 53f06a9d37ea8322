#include "server/report/report_pdf.h"

#include <cairo-pdf.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "server/report/report_content.h"
#include "server/report/report_plots.h"

namespace st::server::report {

namespace {

constexpr double kPageW = 595.276, kPageH = 841.890;  // A4 in points
constexpr double kMargin = 42;
constexpr double kBodyPt = 8.5, kHeadPt = 11.5;

class Pages {
 public:
  Pages(std::string* out, std::string footer) : footer_(std::move(footer)) {
    surface_ = cairo_pdf_surface_create_for_stream(
        [](void* closure, const unsigned char* data, unsigned int length) {
          static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
          return CAIRO_STATUS_SUCCESS;
        },
        out, kPageW, kPageH);
    cr_ = cairo_create(surface_);
    y_ = kMargin;
  }
  ~Pages() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  Pages(const Pages&) = delete;
  Pages& operator=(const Pages&) = delete;

  cairo_t* cr() { return cr_; }
  cairo_surface_t* surface() { return surface_; }
  double& y() { return y_; }
  double width() const { return kPageW - 2 * kMargin; }
  double left() const { return kMargin; }
  double room() const { return kPageH - kMargin - 18 - y_; }

  void new_page() {
    footer();
    cairo_show_page(cr_);
    ++page_;
    y_ = kMargin;
  }
  // Starts a new page unless h points fit on this one.
  void ensure(double h) {
    if (room() < h) new_page();
  }
  void heading(const std::string& text) {
    ensure(kHeadPt + 40);
    y_ += 6;
    cairo_set_source_rgb(cr_, 0.05, 0.2, 0.35);
    DrawText(cr_, kMargin, y_ + kHeadPt, text, kHeadPt, Align::kLeft, true);
    y_ += kHeadPt + 4;
    cairo_set_line_width(cr_, 0.6);
    cairo_move_to(cr_, kMargin, y_);
    cairo_line_to(cr_, kPageW - kMargin, y_);
    cairo_stroke(cr_);
    y_ += 8;
  }
  // A grey line of text saying what is missing.
  void note(const std::string& text) {
    cairo_set_source_rgb(cr_, 0.3, 0.3, 0.3);
    DrawText(cr_, kMargin, y_ + kBodyPt, text, kBodyPt);
    y_ += kBodyPt + 10;
  }
  // Finishes the document; returns Cairo's status.
  cairo_status_t finish() {
    footer();
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    const cairo_status_t status = cairo_surface_status(surface_);
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    return status;
  }

 private:
  void footer() {
    cairo_set_source_rgb(cr_, 0.45, 0.45, 0.45);
    DrawText(cr_, kMargin, kPageH - kMargin + 14, footer_, 7);
    DrawText(cr_, kPageW - kMargin, kPageH - kMargin + 14, "page " + std::to_string(page_), 7, Align::kRight);
  }
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::string footer_;
  double y_ = 0;
  int page_ = 1;
};

void TitleBlock(Pages& p, const SessionReport& r) {
  cairo_t* cr = p.cr();
  cairo_set_source_rgb(cr, 0.05, 0.2, 0.35);
  cairo_rectangle(cr, p.left(), p.y(), p.width(), 4);
  cairo_fill(cr);
  p.y() += 18;
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  DrawText(cr, p.left(), p.y(), "SMART-TROCAR SESSION REPORT", 8, Align::kLeft, true);
  p.y() += 24;
  std::string title = r.title();
  title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  DrawText(cr, p.left(), p.y(), FitText(cr, title, 20, p.width(), true), 20, Align::kLeft, true);
  p.y() += 16;
  const auto fields = TitleFields(r);
  const double col = p.width() / 2;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const double x = p.left() + (i % 2) * col;
    if (i % 2 == 0) p.y() += kBodyPt + 5;
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    DrawText(cr, x, p.y(), fields[i].label, kBodyPt);
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    DrawText(cr, x + 78, p.y(), FitText(cr, fields[i].value, kBodyPt, col - 84), kBodyPt, Align::kLeft, true);
  }
  p.y() += 14;
}

void ScoreCardBlock(Pages& p, const SessionReport& r) {
  cairo_t* cr = p.cr();
  p.heading("Score");
  const auto card = MakeScoreCard(r);
  if (!card) {
    p.note("Not scored yet: the session has no stored result (it is " + std::string(store::ToString(r.session.state)) + ").");
    return;
  }
  const double top = p.y();
  // Left: the number and what it means.
  cairo_set_source_rgb(cr, 0.05, 0.2, 0.35);
  const std::string number = card->score ? std::to_string(static_cast<int>(std::lround(*card->score))) : "-";
  const double w = DrawText(cr, p.left(), top + 34, number, 36, Align::kLeft, true);
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  DrawText(cr, p.left() + w + 4, top + 34, "/ 100", 11);
  double ly = top + 50;
  for (const auto& line : WrapText(cr, card->explanation, 7.5, 190)) {
    DrawText(cr, p.left(), ly, line, 7.5);
    ly += 10;
  }
  // Right: level and probabilities as bars.
  double ry = top + 10;
  const double rx = p.left() + 215;
  if (!card->level.empty()) {
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    DrawText(cr, rx, ry + 4, "Skill level: " + card->level, 11, Align::kLeft, true);
    ry += 16;
    const char* names[3] = {"novice", "intermediate", "expert"};
    for (std::size_t i = 0; i < 3; ++i) {
      const double prob = card->probabilities[i].value_or(0.0);
      cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
      DrawText(cr, rx, ry + 7, names[i], kBodyPt);
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_rectangle(cr, rx + 62, ry, 150, 9);
      cairo_fill(cr);
      SetColour(cr, SeriesColour(i == 2 ? 2 : i == 1 ? 3 : 1));
      cairo_rectangle(cr, rx + 62, ry, 150 * std::clamp(prob, 0.0, 1.0), 9);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      DrawText(cr, rx + 218, ry + 7, card->probabilities[i] ? std::to_string(std::lround(prob * 100)) + " %" : "-", kBodyPt);
      ry += 13;
    }
  } else {
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    for (const auto& line : WrapText(cr, card->no_level, kBodyPt, p.width() - 215)) {
      DrawText(cr, rx, ry + 7, line, kBodyPt);
      ry += 11;
    }
  }
  p.y() = std::max(ly, ry) + 6;
  if (!card->practice.empty()) {
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    DrawText(cr, p.left(), p.y() + kBodyPt, "What to practise", 9.5, Align::kLeft, true);
    p.y() += 14;
    int n = 0;
    for (const auto& pr : card->practice) {
      cairo_set_source_rgb(cr, 0.05, 0.2, 0.35);
      DrawText(cr, p.left(), p.y() + kBodyPt, std::to_string(++n) + ". " + pr.metric, kBodyPt, Align::kLeft, true);
      p.y() += 11;
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
      for (const auto& line : WrapText(cr, pr.advice, kBodyPt, p.width() - 12)) {
        DrawText(cr, p.left() + 12, p.y() + kBodyPt, line, kBodyPt);
        p.y() += 11;
      }
      p.y() += 2;
    }
  }
  p.y() += 4;
}

// A table with a header row, zebra rows, columns at given x offsets (and right-aligned when asked); a
// page break repeats the header.
struct Column {
  std::string title;
  double x, width;
  Align align;
};

void TableHeader(Pages& p, const std::vector<Column>& cols) {
  cairo_t* cr = p.cr();
  cairo_set_source_rgb(cr, 0.88, 0.91, 0.95);
  cairo_rectangle(cr, p.left(), p.y(), p.width(), 13);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  for (const auto& c : cols)
    DrawText(cr, p.left() + (c.align == Align::kRight ? c.x + c.width : c.x), p.y() + 9.5, c.title, 7.5, c.align, true);
  p.y() += 13;
}

void Table(Pages& p, const std::vector<Column>& cols, const std::vector<std::vector<std::string>>& rows) {
  cairo_t* cr = p.cr();
  p.ensure(13 + 12 * std::min<std::size_t>(rows.size(), 3));
  TableHeader(p, cols);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (p.room() < 12) {
      p.new_page();
      TableHeader(p, cols);
    }
    if (i % 2) {
      cairo_set_source_rgb(cr, 0.965, 0.965, 0.965);
      cairo_rectangle(cr, p.left(), p.y(), p.width(), 12);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.08, 0.08, 0.08);
    for (std::size_t k = 0; k < cols.size() && k < rows[i].size(); ++k) {
      const auto& c = cols[k];
      const std::string text = FitText(cr, rows[i][k], 7.5, c.width);
      DrawText(cr, p.left() + (c.align == Align::kRight ? c.x + c.width : c.x), p.y() + 8.8, text, 7.5, c.align);
    }
    p.y() += 12;
  }
  p.y() += 6;
}

void MetricTable(Pages& p, const SessionReport& r) {
  p.heading("Dexterity metrics");
  const auto rows = MetricRows(r);
  if (rows.empty()) {
    const std::string error = MetricsError(r);
    p.note(error.empty() ? "No metrics stored for this session yet." : FitText(p.cr(), error, kBodyPt, p.width()));
    return;
  }
  bool compared = false;
  for (const auto& m : rows) compared = compared || m.expert_mean.has_value();
  std::vector<Column> cols = {{"metric", 0, 176, Align::kLeft}, {"value", 178, 56, Align::kRight},
                              {"unit", 242, 38, Align::kLeft}, {"better", 282, 34, Align::kLeft}};
  if (compared) {
    cols.push_back({"experts: mean \xC2\xB1 SD", 318, 116, Align::kRight});
    cols.push_back({"ahead of experts", 441, 70, Align::kRight});
  }
  std::vector<std::vector<std::string>> table;
  for (const auto& m : rows) {
    std::vector<std::string> row = {m.label, FormatValue(m.value), m.unit == "1" ? "" : m.unit,
                                    m.lower_is_better ? "lower" : m.higher_is_better ? "higher" : ""};
    if (compared) {
      row.push_back(m.expert_mean ? FormatValue(*m.expert_mean) + " \xC2\xB1 " + FormatValue(m.expert_sd.value_or(NAN)) : "-");
      row.push_back(m.ahead_of_experts_pct ? std::to_string(std::lround(*m.ahead_of_experts_pct)) + " %" : "-");
    }
    table.push_back(std::move(row));
  }
  Table(p, cols, table);
}

void PlotsPage(Pages& p, const SessionReport& r) {
  p.heading("Motion");
  // Sized so that the phases and a short events table still fit below on the same page.
  const double speed_h = 215, path_h = 300;
  DrawSpeedPlot(p.cr(), {p.left(), p.y(), p.width(), speed_h}, r.series, r.phases);
  p.y() += speed_h + 14;
  DrawPathPlot(p.cr(), {p.left(), p.y(), p.width(), path_h}, r.series);
  p.y() += path_h + 8;
}

void InstrumentTable(Pages& p, const SessionReport& r) {
  const auto rows = InstrumentRows(r);
  if (rows.empty()) return;
  p.heading("Per instrument");
  std::vector<std::vector<std::string>> table;
  for (const auto& i : rows)
    table.push_back({i.label, FormatClock(i.present_time_s), FormatValue(i.path_length_mm), FormatValue(i.mean_speed_mm_s),
                     FormatValue(i.economy_of_motion), FormatValue(i.idle_time_s), FormatValue(i.submovements)});
  Table(p, {{"instrument", 0, 168, Align::kLeft}, {"tracked", 172, 48, Align::kRight}, {"path (mm)", 226, 54, Align::kRight},
            {"speed (mm/s)", 286, 60, Align::kRight}, {"economy", 352, 42, Align::kRight},
            {"idle (s)", 400, 40, Align::kRight}, {"sub-movements", 448, 63, Align::kRight}},
        table);
}

void PhasesAndEvents(Pages& p, const SessionReport& r) {
  if (!r.phases.empty()) {
    p.heading("Phases");
    std::vector<std::vector<std::string>> rows;
    for (const auto& ph : r.phases)
      rows.push_back({ph.name, FormatClock(ph.from_s), FormatClock(ph.to_s), FormatClock(ph.to_s - ph.from_s)});
    Table(p, {{"phase", 0, 220, Align::kLeft}, {"from", 230, 70, Align::kRight}, {"to", 310, 70, Align::kRight},
              {"duration", 390, 70, Align::kRight}},
          rows);
  }
  p.heading("Events and alerts");
  const auto lines = EventLines(r);
  if (lines.empty()) {
    p.note("No events or alerts were recorded.");
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& l : lines) rows.push_back({FormatClock(l.t_s), l.port, l.what, l.detail});
  Table(p, {{"time", 0, 48, Align::kRight}, {"port", 56, 30, Align::kLeft}, {"what", 90, 190, Align::kLeft},
            {"detail", 284, 227, Align::kLeft}},
        rows);
}

}  // namespace

std::string ReportPdf(const SessionReport& r) {
  std::string out;
  {
    Pages p(&out, "Smart-Trocar \xC2\xB7 " + r.title() + " \xC2\xB7 generated " + r.generated_at);
    cairo_pdf_surface_set_metadata(p.surface(), CAIRO_PDF_METADATA_TITLE, ("Smart-Trocar report: " + r.title()).c_str());
    cairo_pdf_surface_set_metadata(p.surface(), CAIRO_PDF_METADATA_CREATOR, "smart-trocar");
    TitleBlock(p, r);
    ScoreCardBlock(p, r);
    MetricTable(p, r);
    p.new_page();
    PlotsPage(p, r);
    InstrumentTable(p, r);
    PhasesAndEvents(p, r);
    if (const cairo_status_t status = p.finish(); status != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(std::string("cairo pdf: ") + cairo_status_to_string(status));
  }
  return out;
}

}  // namespace st::server::report
