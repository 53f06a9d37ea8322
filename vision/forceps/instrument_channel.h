// The grey channel the forceps detector computes its HOG and edges on. Luminance alone (BGR2GRAY) is a poor
// channel for instruments on tissue: a lit dark shaft or dull steel can be as bright as the tissue behind
// it (on the real sequence in data/lap-tool-tracking a blue-grey shaft reads Y 65 against the tissue's
// 80, while the renderer's black shaft reads 45 against 140), so the outline the forest learnt on renders
// fades in real video. What every instrument shares is its colour: steel and coated shafts are achromatic
// (R ~ G), tissue, blood and fat are red or yellow (R - G 45 and more), which is also what the colour gate
// of part_candidates.h relies on. The channel adds the two cues with the signs under which they agree for
// a dark or grey instrument on tissue:
//
//   c = clamp(chroma_weight (R - G) + (1 - chroma_weight) Y, 0, 255),
//
// so tissue is lifted by its redness and the instrument stays where its luminance puts it (its R - G is
// near 0, or negative for a cool cast): shaft/tissue contrast on that real frame rises from 16 to ~45
// levels at weight 0.5, on renders it stays ~100. Inside the instrument, where R - G is flat, the
// luminance structure (jaw edges, clevis, highlights) is kept at (1 - weight).
// Thread-safety: a free function on values; safe from any thread.
#pragma once
#include <opencv2/core.hpp>

namespace st::vision {

struct InstrumentChannelOptions {
  // Share of R - G in the channel, 0 (plain luminance, as before) to 1 (redness alone, which loses the jaws'
  // edges against the clevis and the shaft). Half: both cues count alike.
  double chroma_weight = 0.5;
};

// 8-bit BGR -> CV_8U channel; an 8-bit grey image is returned as it is (no colour to use). Throws
// std::invalid_argument for other types or an empty image.
cv::Mat InstrumentChannel(const cv::Mat& image, const InstrumentChannelOptions& options = {});

}  // namespace st::vision
