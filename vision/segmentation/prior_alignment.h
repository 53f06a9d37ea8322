// Aligns the shape prior U with the colour likelihood Q: the similarity transform (rotation, scale,
// translation) that moves the prior onto the instrument the colours show, by phase correlation.
//
//   1. Rotation and scale (Fourier-Mellin, Reddy & Chatterji 1996): the magnitude spectra |DFT| of the
//      windowed U and Q do not depend on translation; a rotation of the image by theta rotates them by
//      theta and a scale s scales them by 1/s. In log-polar coordinates (rows: angle, columns: log radius)
//      both become shifts, found by phase correlation of the high-pass-filtered log-polar spectra.
//   2. Translation: U rotated and scaled about the anchor (the tip) is phase-correlated with Q.
//   3. A check: the translation alone (no rotation, no scale) is scored too, and the candidate with the
//      higher penalised correlation peak wins, so a spectrum misled by tissue texture cannot turn a good
//      prior away.
// Each search maximises r p, p = exp(-(x / sigma)^2 / 2) per parameter: the kinematic prior is close,
// so small corrections are favoured (the thesis's penalty map), within a hard window.
// The work runs at work_scale of the image (half size: a quarter of the cost; the sub-pixel peak keeps
// the shift within a pixel of the full-size answer).
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct PriorAlignmentOptions {
  // Resolution of the alignment relative to the image. 0.5: 320x240 from 640x480.
  double work_scale = 0.5;
  // Largest translation searched, image px, and the penalty's sigma. A prior off by up to 20 px (the
  // trocar chain's error at working distance) plus what a rotation about the centroid adds.
  double max_shift_px = 48.0;
  double shift_sigma_px = 40.0;
  // Largest rotation searched and the penalty's sigma, rad (20 and 15 degrees): the prior is off by at
  // most ~10 degrees.
  double max_rotation_rad = 0.35;
  double rotation_sigma_rad = 0.26;
  // Largest |log scale| searched and its sigma: the tip depth from the trocars is within ~15 %.
  double max_log_scale = 0.1;
  // A shaft longer than the crop shows its scale only through its width, so scale is held close to 1.
  double log_scale_sigma = 0.04;
  // Turns step 1 off (translation only).
  bool estimate_rotation_scale = true;
  // Log-polar sampling of the spectra: rows over 360 degrees, columns over log radius.
  int log_polar_angles = 360;
  int log_polar_radii = 128;
  // Side of the square crop about the prior's centroid whose spectrum gives rotation and scale, work px
  // (128 at half size: 256 image px, a few centimetres of shaft at working distance).
  int crop_px = 128;
  // Spectral whitening exponent of the phase correlations (see phase_correlation.h): 1 is pure phase;
  // 0.8 keeps some weight on the shaft's broad shape against the likelihood's speckle (on the rendered
  // scenes 0.6-1.0 all recover the tip within 1 px at the 90th percentile).
  double whitening = 0.8;
  std::string Check() const;
};

struct PriorAlignment {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // the anchor (or the prior's centroid), image px
  double rotation_rad = 0;  // about centre_px, counter-clockwise as the image is displayed (y down)
  double scale = 1;
  Eigen::Vector2d shift_px = Eigen::Vector2d::Zero();  // applied after the rotation
  double peak = 0;             // phase-correlation peak of the chosen candidate
  bool rotation_used = false;  // whether the Fourier-Mellin candidate won the check
  double fourier_mellin_rotation_rad = 0, fourier_mellin_scale = 1;  // what the spectra said (diagnostic)
  // Affine 2x3 mapping a prior pixel to where the alignment puts it (cv::warpAffine's forward map).
  cv::Matx23d image_from_prior() const;
  Eigen::Vector2d Apply(const Eigen::Vector2d& prior_px) const;
};

// prior: CV_8U (non-zero on the instrument); likelihood: CV_32F (bright on the tool) of the prior's size or
// already at the work size (the prior's size x work_scale, rounded), which saves computing it in full.
// An empty prior gives the identity. Throws std::invalid_argument for mismatched inputs or bad options.
// anchor_px: the point rotation and scale act about and the Fourier-Mellin crop centres on (the projected
// tip); the prior's centroid when absent.
PriorAlignment AlignPrior(const cv::Mat& prior, const cv::Mat& likelihood, const PriorAlignmentOptions& options,
                          const std::optional<Eigen::Vector2d>& anchor_px = std::nullopt);

// The prior moved by the alignment (CV_8U, nearest-neighbour edges smoothed by linear interpolation and
// re-thresholded at half).
cv::Mat WarpPrior(const cv::Mat& prior, const PriorAlignment& alignment);

}  // namespace st::vision
