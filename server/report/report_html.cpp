#include "server/report/report_html.h"

#include <cmath>
#include <sstream>

#include "server/report/report_content.h"
#include "server/report/report_plots.h"

namespace st::server::report {

namespace {

constexpr const char* kStyle = R"css(
@page { size: A4; margin: 15mm; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Helvetica", "Arial", sans-serif; font-size: 10pt; color: #111; margin: 0 auto;
       max-width: 190mm; padding: 8mm 0; }
header { border-top: 4px solid #0d3359; padding-top: 4mm; }
.kicker { font-size: 8pt; font-weight: bold; letter-spacing: 0.08em; color: #555; text-transform: uppercase; }
h1 { font-size: 20pt; margin: 2mm 0 3mm; }
h2 { font-size: 12pt; color: #0d3359; border-bottom: 1px solid #0d3359; margin: 6mm 0 3mm; padding-bottom: 1mm; }
dl.fields { display: grid; grid-template-columns: 28mm 1fr 28mm 1fr; gap: 1mm 3mm; margin: 0; }
dl.fields dt { color: #555; }
dl.fields dd { margin: 0; font-weight: bold; }
.card { display: grid; grid-template-columns: 70mm 1fr; gap: 6mm; }
.score { font-size: 34pt; font-weight: bold; color: #0d3359; }
.score small { font-size: 11pt; color: #555; font-weight: normal; }
.explain { font-size: 8pt; color: #444; }
.bar { display: grid; grid-template-columns: 26mm 1fr 12mm; align-items: center; gap: 2mm; margin: 1mm 0; }
.bar meter { width: 100%; height: 3mm; }
ol.practice li { margin-bottom: 2mm; }
ol.practice b { color: #0d3359; }
table { border-collapse: collapse; width: 100%; font-size: 8.5pt; }
th { background: #e1e8f2; text-align: left; padding: 1mm 2mm; }
td { padding: 0.8mm 2mm; vertical-align: top; }
tr:nth-child(even) td { background: #f5f5f5; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 0 0 4mm; break-inside: avoid; }
figure img { width: 100%; height: auto; border: 0; }
.muted { color: #555; }
.alert td { color: #9a2a00; font-weight: bold; }
footer { margin-top: 8mm; font-size: 7.5pt; color: #666; }
.page-break { break-before: page; }
@media print { body { padding: 0; max-width: none; } h2 { break-after: avoid; } tr { break-inside: avoid; } }
)css";

std::string Base64(const std::string& in) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16 | static_cast<unsigned char>(in[i + 1]) << 8 |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[v >> 18 & 63], out += kAlphabet[v >> 12 & 63], out += kAlphabet[v >> 6 & 63], out += kAlphabet[v & 63];
  }
  if (i < in.size()) {
    const bool two = i + 1 < in.size();
    const unsigned v = static_cast<unsigned char>(in[i]) << 16 | (two ? static_cast<unsigned char>(in[i + 1]) << 8 : 0u);
    out += kAlphabet[v >> 18 & 63], out += kAlphabet[v >> 12 & 63];
    out += two ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

void ScoreSection(std::ostream& o, const SessionReport& r) {
  o << "<h2>Score</h2>\n";
  const auto card = MakeScoreCard(r);
  if (!card) {
    o << "<p class=\"muted\">Not scored yet: the session has no stored result (it is " << store::ToString(r.session.state)
      << ").</p>\n";
    return;
  }
  o << "<div class=\"card\"><div><div class=\"score\">"
    << (card->score ? std::to_string(static_cast<int>(std::lround(*card->score))) : "-") << " <small>/ 100</small></div>"
    << "<p class=\"explain\">" << HtmlEscape(card->explanation) << "</p></div><div>";
  if (!card->level.empty()) {
    o << "<p><b>Skill level: " << HtmlEscape(card->level) << "</b></p>\n";
    const char* names[3] = {"novice", "intermediate", "expert"};
    for (std::size_t i = 0; i < 3; ++i) {
      const double p = card->probabilities[i].value_or(0.0);
      o << "<div class=\"bar\"><span>" << names[i] << "</span><meter min=\"0\" max=\"1\" value=\"" << p << "\">"
        << std::lround(p * 100) << " %</meter><span>" << std::lround(p * 100) << " %</span></div>\n";
    }
  } else {
    o << "<p class=\"muted\">" << HtmlEscape(card->no_level) << "</p>";
  }
  o << "</div></div>\n";
  if (!card->practice.empty()) {
    o << "<h3>What to practise</h3>\n<ol class=\"practice\">\n";
    for (const auto& p : card->practice)
      o << "<li><b>" << HtmlEscape(p.metric) << "</b><br>" << HtmlEscape(p.advice) << "</li>\n";
    o << "</ol>\n";
  }
}

void MetricSection(std::ostream& o, const SessionReport& r) {
  o << "<h2>Dexterity metrics</h2>\n";
  const auto rows = MetricRows(r);
  if (rows.empty()) {
    const std::string error = MetricsError(r);
    o << "<p class=\"muted\">" << HtmlEscape(error.empty() ? "No metrics stored for this session yet." : error) << "</p>\n";
    return;
  }
  bool compared = false;
  for (const auto& m : rows) compared = compared || m.expert_mean.has_value();
  o << "<table><thead><tr><th>metric</th><th class=\"num\">value</th><th>unit</th><th>better</th>";
  if (compared) o << "<th class=\"num\">experts: mean &plusmn; SD</th><th class=\"num\">ahead of experts</th>";
  o << "</tr></thead><tbody>\n";
  for (const auto& m : rows) {
    o << "<tr><td>" << HtmlEscape(m.label) << "</td><td class=\"num\">" << FormatValue(m.value) << "</td><td>"
      << HtmlEscape(m.unit == "1" ? "" : m.unit) << "</td><td>"
      << (m.lower_is_better ? "lower" : m.higher_is_better ? "higher" : "") << "</td>";
    if (compared) {
      o << "<td class=\"num\">"
        << (m.expert_mean ? FormatValue(*m.expert_mean) + " &plusmn; " + FormatValue(m.expert_sd.value_or(NAN)) : "-")
        << "</td><td class=\"num\">"
        << (m.ahead_of_experts_pct ? std::to_string(std::lround(*m.ahead_of_experts_pct)) + " %" : "-") << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody></table>\n";
}

void Figure(std::ostream& o, const SessionReport& r, Plot plot, double w, double h, const std::string& alt) {
  o << "<figure><img alt=\"" << HtmlEscape(alt) << "\" width=\"" << w << "\" height=\"" << h
    << "\" src=\"data:image/svg+xml;base64," << Base64(PlotSvg(r, plot, w, h)) << "\"></figure>\n";
}

void InstrumentSection(std::ostream& o, const SessionReport& r) {
  const auto rows = InstrumentRows(r);
  if (rows.empty()) return;
  o << "<h2>Per instrument</h2>\n<table><thead><tr><th>instrument</th><th class=\"num\">tracked</th>"
       "<th class=\"num\">path (mm)</th><th class=\"num\">mean speed (mm/s)</th><th class=\"num\">economy</th>"
       "<th class=\"num\">idle (s)</th><th class=\"num\">sub-movements</th></tr></thead><tbody>\n";
  for (const auto& i : rows)
    o << "<tr><td>" << HtmlEscape(i.label) << "</td><td class=\"num\">" << FormatClock(i.present_time_s)
      << "</td><td class=\"num\">" << FormatValue(i.path_length_mm) << "</td><td class=\"num\">" << FormatValue(i.mean_speed_mm_s)
      << "</td><td class=\"num\">" << FormatValue(i.economy_of_motion) << "</td><td class=\"num\">" << FormatValue(i.idle_time_s)
      << "</td><td class=\"num\">" << FormatValue(i.submovements) << "</td></tr>\n";
  o << "</tbody></table>\n";
}

void EventSection(std::ostream& o, const SessionReport& r) {
  if (!r.phases.empty()) {
    o << "<h2>Phases</h2>\n<table><thead><tr><th>phase</th><th class=\"num\">from</th><th class=\"num\">to</th>"
         "<th class=\"num\">duration</th></tr></thead><tbody>\n";
    for (const auto& p : r.phases)
      o << "<tr><td>" << HtmlEscape(p.name) << "</td><td class=\"num\">" << FormatClock(p.from_s) << "</td><td class=\"num\">"
        << FormatClock(p.to_s) << "</td><td class=\"num\">" << FormatClock(p.to_s - p.from_s) << "</td></tr>\n";
    o << "</tbody></table>\n";
  }
  o << "<h2>Events and alerts</h2>\n";
  const auto lines = EventLines(r);
  if (lines.empty()) {
    o << "<p class=\"muted\">No events or alerts were recorded.</p>\n";
    return;
  }
  o << "<table><thead><tr><th class=\"num\">time</th><th>port</th><th>what</th><th>detail</th></tr></thead><tbody>\n";
  for (const auto& l : lines)
    o << "<tr" << (l.what.rfind("ALERT", 0) == 0 ? " class=\"alert\"" : "") << "><td class=\"num\">" << FormatClock(l.t_s)
      << "</td><td>" << HtmlEscape(l.port) << "</td><td>" << HtmlEscape(l.what) << "</td><td>" << HtmlEscape(l.detail)
      << "</td></tr>\n";
  o << "</tbody></table>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReportHtml(const SessionReport& r) {
  std::ostringstream o;
  std::string title = r.title();
  title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Smart-Trocar report: "
    << HtmlEscape(r.title()) << "</title>\n<style>" << kStyle << "</style>\n</head><body>\n<header><div class=\"kicker\">"
    << "Smart-Trocar session report</div>\n<h1>" << HtmlEscape(title) << "</h1>\n<dl class=\"fields\">\n";
  for (const auto& f : TitleFields(r)) o << "<dt>" << HtmlEscape(f.label) << "</dt><dd>" << HtmlEscape(f.value) << "</dd>\n";
  o << "</dl></header>\n<main>\n";
  ScoreSection(o, r);
  MetricSection(o, r);
  o << "<h2 class=\"page-break\">Motion</h2>\n";
  Figure(o, r, Plot::kSpeed, 720, 300, "tip speed of each instrument over the session");
  Figure(o, r, Plot::kPath, 720, 480, "tip path of each instrument seen from above, room x-y plane");
  InstrumentSection(o, r);
  EventSection(o, r);
  o << "</main>\n<footer>Smart-Trocar &middot; " << HtmlEscape(r.title()) << " &middot; generated " << HtmlEscape(r.generated_at)
    << ". Metrics: analytics/metrics (formulas in instrument_metrics.h); speed plotted from the same resampled, "
       "6 Hz-smoothed trajectories.</footer>\n</body></html>\n";
  return o.str();
}

}  // namespace st::server::report
