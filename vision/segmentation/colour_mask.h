// The final instrument mask from the aligned prior and the colour likelihood (the thesis's "colour
// mask"): the prior's border expanded (dilate, then blur) to tolerate a pixel or two of edge misalignment,
// the likelihood weighted by it and thresholded, and a morphological close then open, which fills the
// highlights a metal surface leaves in the colour test and removes isolated specks.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct ColourMaskOptions {
  // Border expansion, px: a few pixels cover the residual alignment error (within 2 px) and the
  // anti-aliased silhouette.
  int dilate_px = 4;
  // Blur of the expanded prior, Gaussian sigma in px: a soft border, so colour evidence decides there.
  double blur_sigma_px = 2.0;
  // Threshold on prior weight x likelihood; 0.5 = the likelihood's half point (z_half robust sigmas)
  // inside the prior.
  double threshold = 0.35;
  // Closing then opening radii, px: the close fills highlight gaps up to ~2 close_px wide on the shaft;
  // the open removes specks smaller than ~2 open_px.
  int close_px = 3;
  int open_px = 1;
  std::string Check() const;
};

// aligned_prior: CV_8U (non-zero on the instrument); likelihood: CV_32F of its size. Returns CV_8U 0/255.
cv::Mat ColourMask(const cv::Mat& aligned_prior, const cv::Mat& likelihood, const ColourMaskOptions& options);

// Sorensen-Dice 2 |A and B| / (|A| + |B|) of two CV_8U masks (non-zero = in the set); 1 when both are
// empty. Throws std::invalid_argument for masks of different sizes or types.
double Dice(const cv::Mat& a, const cv::Mat& b);

}  // namespace st::vision
