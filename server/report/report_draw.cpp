#include "server/report/report_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace st::server::report {

namespace {

constexpr Rgb kPalette[] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                            {0.902, 0.624, 0.000}, {0.800, 0.475, 0.655}, {0.337, 0.706, 0.914}};
constexpr std::size_t kColours = sizeof kPalette / sizeof kPalette[0];

void Face(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace

Rgb SeriesColour(std::size_t i) { return kPalette[i % kColours]; }

std::string SeriesColourHex(std::size_t i) {
  const Rgb c = SeriesColour(i);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(c.r * 255)),
                static_cast<int>(std::lround(c.g * 255)), static_cast<int>(std::lround(c.b * 255)));
  return buf;
}

void SetColour(cairo_t* cr, const Rgb& c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold) {
  Face(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

double DrawText(cairo_t* cr, double x, double y, const std::string& text, double size, Align align, bool bold) {
  const double w = TextWidth(cr, text, size, bold);
  const double x0 = align == Align::kLeft ? x : align == Align::kCentre ? x - w / 2 : x - w;
  cairo_move_to(cr, x0, y);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  return w;
}

std::string FitText(cairo_t* cr, const std::string& text, double size, double width, bool bold) {
  if (TextWidth(cr, text, size, bold) <= width) return text;
  const std::string ellipsis = "\xE2\x80\xA6";
  std::string cut = text;
  while (!cut.empty()) {
    // Drop one whole UTF-8 character from the end: its continuation bytes, then its lead byte.
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80) cut.pop_back();
    if (!cut.empty()) cut.pop_back();
    if (TextWidth(cr, cut + ellipsis, size, bold) <= width) return cut + ellipsis;
  }
  return "";
}

std::vector<std::string> WrapText(cairo_t* cr, const std::string& text, double size, double width, bool bold) {
  std::istringstream words(text);
  std::vector<std::string> lines;
  std::string word, line;
  while (words >> word) {
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextWidth(cr, candidate, size, bold) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
  }
  if (!line.empty()) lines.push_back(line);
  for (auto& l : lines) l = FitText(cr, l, size, width, bold);
  return lines;
}

std::vector<double> NiceTicks(double lo, double hi, int n) {
  if (!(hi > lo) || n < 1) return {lo};
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return ticks;
}

std::string TickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace st::server::report
