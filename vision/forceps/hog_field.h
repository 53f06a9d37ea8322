// Dense HOG features (Dalal and Triggs 2005) of 50x50 px patches on a 5 px grid, computed once per frame
// and read lazily: a part forest touches only the few features on its paths, so no per-patch descriptor
// is ever assembled.
//
// Layout (the 9 bins and 50x50 patches): gradients by [-1 0 1] differences, unsigned orientation
// in 9 bins of 20 degrees with linear interpolation between neighbouring bins, magnitude-weighted; cells of
// 10x10 px; blocks of 2x2 cells normalised by L2-Hys (L2, clip at 0.2, L2 again); a patch holds 4x4 blocks
// at a stride of one cell, 16 x 36 = 576 features, feature f = (4 by + bx) 36 + (4 cell + bin). The grid is
// global: the patch centred on image pixel (5 i, 5 j) has the same features whatever region was computed,
// and patches may be centred up to the image border (the image is edge-replicated by 25 px).
// Thread-safety: a HogField is immutable after construction; reads are const.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace st::vision {

class HogField {
 public:
  static constexpr int kGrid = 5;          // px between patch centres
  static constexpr int kPatch = 50;        // px
  static constexpr int kBins = 9;
  static constexpr int kFeatures = 576;

  // grey: CV_8U image; region: the patch centres wanted (image px, clipped to the image). Throws
  // std::invalid_argument for an empty or non-8-bit image.
  HogField(const cv::Mat& grey, const cv::Rect& region);

  // Grid range of patch centres: column i covers x = 5 i, row j covers y = 5 j.
  int i0() const { return i0_; }
  int j0() const { return j0_; }
  int i1() const { return i1_; }  // exclusive
  int j1() const { return j1_; }

  // Feature f of the patch centred at grid (i, j); i in [i0, i1), j in [j0, j1), f in [0, 576).
  float feature(int i, int j, int f) const {
    const int block = f / 36, k = f % 36;
    const int bx = block % 4, by = block / 4;
    return blocks_[(static_cast<size_t>(j - j0_ + 2 * by) * block_cols_ + (i - i0_ + 2 * bx)) * 36 + k];
  }
  // All 576 features of one patch (for training).
  void features(int i, int j, float* out) const;
  // Mean gradient magnitude per pixel over the patch's central 30x30 px: a cheap gate for empty patches.
  float energy(int i, int j) const;

 private:
  int i0_ = 0, j0_ = 0, i1_ = 0, j1_ = 0;
  int block_cols_ = 0, block_rows_ = 0;
  std::vector<float> blocks_;   // per block position on the 5 px grid, 36 normalised values
  std::vector<float> energy_;   // per 5x5 sub-cell, summed magnitude
  int sub_cols_ = 0;
};

}  // namespace st::vision
