// The colour likelihood map Q: how unlike the tissue each pixel's colour is, from the features that best
// separate instruments from tissue (Allan et al., used by the kinematic-prior thesis): hue and saturation,
// the opponent channels G - R and B - (G + R), and the distance to the tissue colour.
//
// The tissue's statistics are estimated from the frame itself, outside the (dilated) shape prior, robustly:
// per feature the median m_k and the scaled median absolute deviation s_k = 1.4826 MAD_k. A pixel's score
// is the weighted mean of its robust distances z_k = |f_k - m_k| / s_k (for saturation one-sided,
// (m_s - S) / s_s: steel and black-coated instruments are achromatic, redder-than-tissue blood is not a
// tool), and Q = z^2 / (z^2 + z_half^2) in [0, 1]: 0 on tissue, 1/2 at z_half robust sigmas, towards 1 on
// the instrument. (The thesis's map is the complement, dark on the tool; bright-on-tool makes alignment
// a correlation peak rather than a minimum.) Hue is circular and trusted only as far as the pixel has
// colour (its distance is scaled by min(1, S / 0.15)).
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

// Robust statistics of the tissue's colour features (hue in degrees, saturation 0..1, opponents and BGR
// in grey levels).
struct TissueColourModel {
  double hue_deg = 0, saturation = 0, g_minus_r = 0, b_minus_gr = 0;
  std::array<double, 3> bgr{};
  double hue_scale = 1, saturation_scale = 1, g_minus_r_scale = 1, b_minus_gr_scale = 1, bgr_scale = 1;
  int samples = 0;
};

struct ColourLikelihoodOptions {
  // Feature weights (relative). Saturation carries most: it is what makes metal and black coating stand
  // out from wet tissue under any exposure; the others reject tissue-coloured grey (smoke, highlights) less
  // well on their own but add evidence. Hue, G-R, B-(G+R), distance to the tissue colour.
  double w_saturation = 0.5, w_hue = 0.1, w_g_minus_r = 0.15, w_b_minus_gr = 0.1, w_tissue_distance = 0.15;
  // Robust sigmas at which Q = 1/2. 3 sigmas: a tissue pixel is below it 99 % of the time under a
  // Gaussian model.
  double z_half = 3.0;
  // Margin around the shape prior left out of the tissue statistics, px: covers a prior displaced by the
  // kinematic error the alignment corrects (20 px) with room to spare.
  int exclusion_margin_px = 30;
  // Sample every n-th pixel in each direction for the statistics; 4 gives ~19 000 samples at 640x480,
  // plenty for medians, at 1/16 of the cost.
  int sample_stride = 4;
  // Floors on the robust scales so that a flat synthetic or saturated region never divides by ~0.
  double min_hue_scale_deg = 2.0, min_saturation_scale = 0.02, min_grey_scale = 3.0;
  std::string Check() const;
};

// From the frame outside the prior (prior_mask: CV_8U, non-zero on the instrument; may be empty for
// "no prior", then the whole frame is used). Throws std::invalid_argument for a non-BGR image, a mask of
// another size, or fewer than 100 tissue samples.
TissueColourModel EstimateTissueColour(const cv::Mat& bgr, const cv::Mat& prior_mask, const ColourLikelihoodOptions& options);

// CV_32F of the image's size, Q in [0, 1].
cv::Mat ToolLikelihood(const cv::Mat& bgr, const TissueColourModel& tissue, const ColourLikelihoodOptions& options);

}  // namespace st::vision
