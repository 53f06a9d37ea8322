#include "vision/forceps/burnt_in_text.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

struct Glyph {
  cv::Rect box;
};

// A line's band: the running means of its glyphs' tops and bottoms, which letters with ascenders and
// descenders straddle.
struct Line {
  std::vector<Glyph> glyphs;
  double top = 0, bottom = 0;
  double height() const { return bottom - top; }
  void Add(const Glyph& g) {
    glyphs.push_back(g);
    const double n = static_cast<double>(glyphs.size());
    top += (g.box.y - top) / n;
    bottom += (g.box.br().y - bottom) / n;
  }
  // Share of the smaller of the glyph's and the band's heights that they have in common.
  double Overlap(const Glyph& g) const {
    const double common = std::min<double>(bottom, g.box.br().y) - std::max<double>(top, g.box.y);
    return common / std::max(1.0, std::min<double>(height(), g.box.height));
  }
};

}  // namespace

std::string BurntInTextOptions::Check() const {
  if (min_luminance < 0 || min_luminance > 255 || min_contrast < 1 || min_contrast > 255)
    return "burnt-in text min_luminance must be in [0, 255] and min_contrast in [1, 255]";
  if (!(min_glyph_height_share > 0 && max_glyph_height_share > min_glyph_height_share && max_glyph_height_share < 0.5))
    return "burnt-in text glyph height shares must satisfy 0 < min < max < 0.5";
  if (!(max_glyph_aspect > 0 && max_fill > 0 && max_fill <= 1)) return "burnt-in text max_glyph_aspect must be positive and max_fill in (0, 1]";
  if (!(opening_glyph_share > 0 && opening_glyph_share < 1)) return "burnt-in text opening_glyph_share must be in (0, 1)";
  if (min_glyphs < 2 || !(min_span_share > 0 && min_span_share <= 1) || !(max_gap_heights > 0) || !(margin_heights >= 0))
    return "burnt-in text needs min_glyphs >= 2, min_span_share in (0, 1], max_gap_heights > 0, margin_heights >= 0";
  return "";
}

std::vector<cv::Rect> FindBurntInText(const cv::Mat& bgr, const BurntInTextOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument(e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("burnt-in text: the image must be 8-bit BGR");
  if (!options.enabled) return {};
  cv::Mat luminance, excess, mask;
  cv::cvtColor(bgr, luminance, cv::COLOR_BGR2GRAY);
  // White top-hat: the luminance above its opening by a square a third of a mid-sized glyph wide, wider
  // than a stroke (which the opening removes) and narrower than a highlight blob (which it keeps).
  const double min_h = options.min_glyph_height_share * bgr.rows, max_h = options.max_glyph_height_share * bgr.rows;
  const int side = 2 * static_cast<int>(std::lround(0.5 * options.opening_glyph_share * 0.5 * (min_h + max_h))) + 1;
  cv::morphologyEx(luminance, excess, cv::MORPH_TOPHAT, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  mask = (luminance >= options.min_luminance) & (excess >= options.min_contrast);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Glyph> glyphs;
  for (int k = 1; k < n; ++k) {
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT), area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (h < min_h || h > max_h || w > options.max_glyph_aspect * h) continue;
    // A box at least half as wide as tall and filled is a blob (a highlight); a narrow one is a stroke (l, i, 1).
    if (2 * w >= h && area > options.max_fill * w * h) continue;
    const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP), w, h);
    glyphs.push_back({box});
  }
  // Left to right, each glyph joins the line whose band it shares most of (half at least) when their heights
  // are alike (x-height letters against capitals and descenders: within a factor 2.5).
  std::sort(glyphs.begin(), glyphs.end(), [](const Glyph& a, const Glyph& b) { return a.box.x < b.box.x; });
  std::vector<Line> lines;
  for (const Glyph& g : glyphs) {
    Line* home = nullptr;
    double best = 0.5;
    for (Line& l : lines) {
      const double overlap = l.Overlap(g), ratio = g.box.height / std::max(1.0, l.height());
      if (overlap >= best && ratio >= 0.4 && ratio <= 2.5) home = &l, best = overlap;
    }
    if (!home) home = &lines.emplace_back();
    home->Add(g);
  }
  std::vector<cv::Rect> out;
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  for (Line& l : lines) {
    // Runs of glyphs without a gap wider than max_gap_heights: one line may hold two captions, or a caption
    // and a speck far off.
    size_t start = 0;
    for (size_t k = 1; k <= l.glyphs.size(); ++k) {
      const bool ends = k == l.glyphs.size() || l.glyphs[k].box.x - l.glyphs[k - 1].box.br().x > options.max_gap_heights * l.height();
      if (!ends) continue;
      cv::Rect box = l.glyphs[start].box;
      for (size_t m = start + 1; m < k; ++m) box |= l.glyphs[m].box;
      if (static_cast<int>(k - start) >= options.min_glyphs && box.width >= options.min_span_share * bgr.cols) {
        const int margin = static_cast<int>(std::ceil(options.margin_heights * l.height()));
        out.push_back(cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) & image);
      }
      start = k;
    }
  }
  return out;
}

}  // namespace st::vision
