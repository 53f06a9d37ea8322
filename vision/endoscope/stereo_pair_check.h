// Which of the paper's line pairs bound a shaft: instruments are grey (black shaft, steel, white
// highlights) and tissue is chromatic, so between a shaft's borders the pixels are grey and just outside
// both borders they are chromatic. The long highlight stripe along a lit shaft makes border-like
// segments too; a pair of one border and that stripe is grey inside but grey beyond the stripe as well,
// and fails the test. A pixel is chromatic when its chroma (BGR minus its grey level) is at least
// min_tissue_chroma times its grey level (plus dark_level) long and no channel is clipped (a clipped
// highlight has lost its colour).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "vision/endoscope/hough_shafts.h"

namespace st::vision {

struct ShaftPairCheckOptions {
  // Chroma length over (grey level + dark_level) from which a pixel is tissue: the ratio stays with the
  // tissue in the instrument's shadow or in blood, where the chroma's length itself drops; perfused
  // tissue is 0.5-0.9, steel ~0, the black shaft under sensor noise ~0.15 (dark_level keeps noise on black
  // from counting as colour).
  double min_tissue_chroma = 0.3;
  double dark_level = 10.0;
  double clipped_level = 250.0;
  // Offset of the outside samples beyond each border: this share of the pair's width, at least 2 px.
  double outside_widths = 0.25;
  // Shares of the samples that must be grey inside and chromatic outside each border.
  double min_inside_grey = 0.6;
  double min_outside_tissue = 0.5;
  int samples = 24;
  std::string Check() const;
};

// True when the pair's interior is grey and both its sides are tissue, over the two borders' overlap.
bool PairBoundsShaft(const cv::Mat& bgr, const ShaftPair& pair, const ShaftPairCheckOptions& options);

}  // namespace st::vision
