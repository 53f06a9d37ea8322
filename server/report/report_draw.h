// Small drawing helpers shared by the PDF pages and the plots: boxes, a colour-blind-safe palette
// (Okabe and Ito), text with alignment through Cairo's toy font API, and round axis ticks.
// Thread-safety: free functions on a caller-owned cairo_t; safe from any thread.
#pragma once
#include <cairo.h>

#include <string>
#include <vector>

namespace st::server::report {

struct Box {
  double x = 0, y = 0, w = 0, h = 0;  // points (PDF) or pixels (SVG); y grows downwards
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// The i-th series colour (cycles): Okabe-Ito blue, vermillion, bluish green, orange, reddish purple,
// sky blue, which stay distinct for the common colour-vision deficiencies and in grey print.
Rgb SeriesColour(std::size_t i);
// The same as a CSS hex colour ("#0072b2").
std::string SeriesColourHex(std::size_t i);
void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

enum class Align { kLeft, kCentre, kRight };

// Draws text with its baseline at y; returns the advance width. bold selects the bold face.
double DrawText(cairo_t* cr, double x, double y, const std::string& text, double size, Align align = Align::kLeft,
                bool bold = false);
double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold = false);
// The longest prefix of text (cut at a word, with an ellipsis) that fits in width.
std::string FitText(cairo_t* cr, const std::string& text, double size, double width, bool bold = false);
// Words of text broken into lines no wider than width.
std::vector<std::string> WrapText(cairo_t* cr, const std::string& text, double size, double width, bool bold = false);

// About n round tick values (1, 2, 5 x 10^k steps) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int n);
// A tick label without trailing zeros ("0.5", "120", "1500").
std::string TickLabel(double v);

}  // namespace st::server::report
