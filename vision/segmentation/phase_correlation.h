// Phase correlation with a correlation surface the caller can weigh (cv::phaseCorrelate returns only its
// peak), used by the prior alignment for translation and, in log-polar coordinates, rotation and scale.
//
// For images a and b of one size with spectra A and B, the surface is
//   r(t) = IDFT( A conj(B) / |A conj(B)|^w ),
// centred so that t = 0 sits at (cols / 2, rows / 2). w = 1 is pure phase correlation (every frequency
// counts alike, a sharp peak at the shift that maps b onto a: a(x) ~ b(x - t)); w = 0 is plain
// cross-correlation; between, the low frequencies of broad shapes keep some weight against noise.
// The peak is searched inside a window |t_x| <= max_x, |t_y| <= max_y maximising r(t) p(t), p a penalty
// in [0, 1] favouring small shifts, and refined to sub-pixel by a parabola through r at the peak's
// neighbours in each direction.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <Eigen/Core>
#include <functional>

#include <opencv2/core.hpp>

namespace st::vision {

// a, b: CV_32F of one size. Throws std::invalid_argument otherwise or for whitening outside [0, 1].
cv::Mat CorrelationSurface(const cv::Mat& a, const cv::Mat& b, double whitening);

struct CorrelationPeak {
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  // (x, y): a(p) ~ b(p - shift)
  double value = 0;      // r at the integer peak
  double weighted = 0;   // r p at the integer peak, the quantity maximised
};

// penalty(dx, dy) in [0, 1]; max_x, max_y in surface pixels.
CorrelationPeak FindPeak(const cv::Mat& surface, int max_x, int max_y, const std::function<double(double, double)>& penalty);

// Swaps the quadrants of a DFT-sized matrix so that index (0, 0) moves to (cols / 2, rows / 2): zero
// shift or zero frequency in the centre.
void SwapQuadrants(cv::Mat& m);

// Mean removed, then multiplied by the Hann window (OpenCV's createHanningWindow), so that the image
// borders do not add a cross of false frequencies to the spectrum.
cv::Mat Windowed(const cv::Mat& image_f32, const cv::Mat& hann);

}  // namespace st::vision
