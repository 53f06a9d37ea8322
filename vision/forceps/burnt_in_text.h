// Burnt-in text of recorded laparoscopic video: captions, timestamps and the recorder's overlays are drawn
// into the frames (the real sequence in data/lap-tool-tracking carries a white subtitle over the jaws in 93
// of its 150 frames). Their glyphs are thin bright strokes with sharp ends and corners, which the part
// forest reads as jaw tips: on that sequence's captioned frames most of the 14 tip hypotheses lay on
// letters. The detector finds lines of glyphs so that the part search can leave them out.
//
// A glyph pixel is bright (luminance at least min_luminance) and stands out by at least min_contrast in
// the white top-hat (the luminance above its morphological opening) by a square wider than a stroke: a
// stroke 1-4 px wide vanishes in the opening, a highlight wider than the square (wet tissue, a polished jaw
// seen side-on) stays in it and is not a glyph; dense text does not lift the background, as a window mean
// would. Connected glyph pixels make a glyph when its box is letter-sized (height a share of the
// image's, no wider than a short word) and its pixels fill at most max_fill of the box (strokes, not blobs).
// Glyphs sharing a line's band (half their height or more, heights within a factor 2.5, so that capitals,
// x-height letters and descenders join one line) make a text line when there are at least
// min_glyphs of them spanning min_span_share of the image's width with no gap wider than max_gap_heights
// glyph heights: the specks of a wet surface are neither letter-sized nor lined up.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace st::vision {

struct BurntInTextOptions {
  bool enabled = true;
  // Caption glyphs are drawn white or near-white (8-bit luminance 200-255 on the real sequence) over
  // tissue of 60-150.
  int min_luminance = 170;
  int min_contrast = 60;  // top-hat, levels
  // Side of the opening's square as a share of a mid-sized glyph's height (the mean of the two limits
  // below): a third, 9 px at 480 rows, 5 px at 288, above the strokes of subtitles (2-4 px).
  double opening_glyph_share = 0.33;
  // Glyph height as a share of the image height: subtitles are 3-6 % of it (10-16 px of the real 288),
  // timestamps and overlays down to 2 %.
  double min_glyph_height_share = 0.02, max_glyph_height_share = 0.09;
  double max_glyph_aspect = 4.0;  // box width / height: a letter or a few touching ones
  double max_fill = 0.6;          // glyph pixels / box area
  int min_glyphs = 5;
  double min_span_share = 0.15;   // of the image width
  double max_gap_heights = 4.0;   // largest gap between neighbouring glyphs of a line, in glyph heights
  // Margin around a line's box, in glyph heights: a patch centred beside a letter still sees it.
  double margin_heights = 0.5;
  std::string Check() const;
};

// The boxes (px, clipped to the image) of the text lines burnt into an 8-bit BGR image; none when disabled.
// Throws std::invalid_argument for a non-BGR image or options failing Check().
std::vector<cv::Rect> FindBurntInText(const cv::Mat& bgr, const BurntInTextOptions& options = {});

}  // namespace st::vision
