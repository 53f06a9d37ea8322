// The 2D Frangi vesselness filter (Frangi et al., MICCAI 1998), used at a low scale as an edge and tip
// detector (Agustinos and Voros, CARE 2015):
//   H = Hessian of the image smoothed by a Gaussian of standard deviation sigma, scale-normalised by
//   sigma^2; eigenvalues l1, l2 with |l1| <= |l2|;
//   V = 0 when l2 > 0 (a dark valley, not a bright ridge), else
//   V = exp(-Rb^2 / (2 beta^2)) (1 - exp(-S^2 / (2 c^2))),  Rb = l1 / l2,  S = sqrt(l1^2 + l2^2),
//   c = c_fraction * max S over the filtered region.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace st::vision {

struct FrangiOptions {
  // Gaussian scale, pixels of the image filtered. 2 (the paper) keeps the response on the borders of a
  // shaft rather than on its whole width, whose apparent size varies with depth and orientation.
  double sigma = 2.0;
  // Blobness sensitivity. 0.5 (the paper, after Frangi) suppresses isotropic blobs such as speculars.
  double beta = 0.5;
  // Structureness constant c as a fraction of the largest S in the region: 0.5 (the paper) makes the
  // filter independent of the image contrast.
  double c_fraction = 0.5;
  // Empty when usable, else what is wrong.
  std::string Check() const;
};

// The scale-normalised Hessian of a single-channel image: three CV_32F planes xx, xy, yy.
struct Hessian {
  cv::Mat xx, xy, yy;
};
// Throws std::invalid_argument for an empty or multi-channel image or a non-positive sigma.
Hessian ComputeHessian(const cv::Mat& grey, double sigma);

// Frangi response (CV_32F, 0..1) of the Hessian inside roi (the whole image when roi is empty); pixels
// outside roi are 0. c is taken from the largest S inside roi.
cv::Mat FrangiResponse(const Hessian& hessian, const FrangiOptions& options, cv::Rect roi = cv::Rect());

// Convenience: ComputeHessian then FrangiResponse on the whole image.
cv::Mat FrangiFilter(const cv::Mat& grey, const FrangiOptions& options);

}  // namespace st::vision
