// The kinematic priors of the forceps CRF, fitted from ground-truth part positions (the paper estimates
// them from annotated frames):
//   relative length  r = ln(|C L| / |C R|) ~ N(mu_r, sigma_r)            Psi_RLen, peak-normalised, fitted on
//                    the open samples (closed jaws have r = 0 in every view and would narrow it)
//   rotation         theta = (angle(d, L - C), angle(d, R - C)), d = C - S, signed, rad;
//                    Psi_Rot = sum_n w_n exp(-1/2 (theta - mu_n)^T Sigma_n^-1 (theta - mu_n)), n in
//                    {closed, open}: a two-component Gaussian mixture, each component peak-normalised so that
//                    the value is a likelihood in [0, 1] usable as a confidence
// Both are robust: (1 - w) times the above plus w, w the outlier share.
// The components are fitted on the frames whose true opening is below / above closed_below_rad, as the
// paper clusters its training samples into closed and open by hand.
// Thread-safety: a ForcepsPriors is a plain value; its methods are const.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace st::vision {

struct PartPoints {
  // Image px; zero until set (a lost pose's parts), as Eigen leaves its vectors uninitialised.
  Eigen::Vector2d left = Eigen::Vector2d::Zero(), right = Eigen::Vector2d::Zero(), joint = Eigen::Vector2d::Zero(), shaft = Eigen::Vector2d::Zero();
};

struct ForcepsPriorsOptions {
  // True opening below which a training sample belongs to the closed component, rad (about 14 degrees).
  double closed_below_rad = 0.25;
  // Floor on the standard deviations, rad and log-ratio: a prior fitted on few samples must not be sharper
  // than the detector's localisation (a few px over jaws of 40-100 px).
  double min_sigma = 0.05;
  // Share of a uniform outlier component in both priors: a jaw pointing at the camera is foreshortened far
  // beyond the training spread of the image ratio and angles, and must stay possible, just less likely.
  double outlier_share = 0.15;
  std::string Check() const;
};

struct ForcepsPriors {
  double log_ratio_mean = 0.0, log_ratio_sigma = 0.2;
  struct Component {
    double weight = 0.5;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d inverse_covariance = Eigen::Matrix2d::Identity();
  };
  Component closed, open;
  double outlier_share = 0.0;

  double RelativeLength(const PartPoints& p) const;  // (0, 1]
  double Rotation(const PartPoints& p) const;        // [w, 1], robust: the CRF's potential
  double Shape(const PartPoints& p) const;           // [0, 1], without the outlier share: the confidence
};

// The two angles theta of the rotation prior.
Eigen::Vector2d PartAngles(const PartPoints& p);

// Fits the priors; throws std::invalid_argument with fewer than 3 samples in either component.
ForcepsPriors FitForcepsPriors(const std::vector<PartPoints>& samples, const std::vector<double>& opening_rad,
                               const ForcepsPriorsOptions& options = {});

}  // namespace st::vision
