#include "vision/forceps/forceps_priors.h"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

double Angle(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
}

double Peak(const ForcepsPriors::Component& c, const Eigen::Vector2d& theta) {
  const Eigen::Vector2d e = theta - c.mean;
  return c.weight * std::exp(-0.5 * e.dot(c.inverse_covariance * e));
}

ForcepsPriors::Component Fit(const std::vector<Eigen::Vector2d>& x, double weight, double min_sigma) {
  ForcepsPriors::Component c;
  c.weight = weight;
  for (const auto& v : x) c.mean += v;
  c.mean /= static_cast<double>(x.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& v : x) cov += (v - c.mean) * (v - c.mean).transpose();
  cov /= static_cast<double>(x.size() - 1);
  cov += min_sigma * min_sigma * Eigen::Matrix2d::Identity();
  c.inverse_covariance = cov.inverse();
  return c;
}

}  // namespace

std::string ForcepsPriorsOptions::Check() const {
  if (!(closed_below_rad > 0 && closed_below_rad < 1.5)) return "closed_below_rad must be in (0, 1.5)";
  if (!(min_sigma > 0 && min_sigma < 1)) return "min_sigma must be in (0, 1)";
  if (!(outlier_share >= 0 && outlier_share < 1)) return "outlier_share must be in [0, 1)";
  return "";
}

Eigen::Vector2d PartAngles(const PartPoints& p) {
  const Eigen::Vector2d d = p.joint - p.shaft;
  return {Angle(d, p.left - p.joint), Angle(d, p.right - p.joint)};
}

double ForcepsPriors::RelativeLength(const PartPoints& p) const {
  const double cl = (p.left - p.joint).norm(), cr = (p.right - p.joint).norm();
  if (cl < 1e-6 || cr < 1e-6) return 1e-6;
  const double z = (std::log(cl / cr) - log_ratio_mean) / log_ratio_sigma;
  return (1 - outlier_share) * std::exp(-0.5 * z * z) + outlier_share;
}

double ForcepsPriors::Shape(const PartPoints& p) const {
  const Eigen::Vector2d theta = PartAngles(p);
  // Peak-normalised per component and weighted by the heavier one, so that the best shape scores 1.
  const double wmax = std::max(closed.weight, open.weight);
  return std::min(1.0, (Peak(closed, theta) + Peak(open, theta)) / wmax);
}

double ForcepsPriors::Rotation(const PartPoints& p) const { return (1 - outlier_share) * Shape(p) + outlier_share; }

ForcepsPriors FitForcepsPriors(const std::vector<PartPoints>& samples, const std::vector<double>& opening_rad,
                               const ForcepsPriorsOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps priors: " + e);
  if (samples.size() != opening_rad.size()) throw std::invalid_argument("forceps priors: one opening per sample");
  std::vector<Eigen::Vector2d> closed, open;
  std::vector<double> ratios;
  for (size_t k = 0; k < samples.size(); ++k) {
    (opening_rad[k] < options.closed_below_rad ? closed : open).push_back(PartAngles(samples[k]));
    const double cl = (samples[k].left - samples[k].joint).norm(), cr = (samples[k].right - samples[k].joint).norm();
    // The ratio is learned from open jaws only: closed jaws meet in one tip, so their ratio is 1 whatever
    // the view, and with a third of the samples closed the Gaussian came out too narrow for open jaws seen
    // foreshortened (sigma 0.34 -> 0.47), which made the CRF read them as closed. A closed reading (one
    // hypothesis for both tips) sits at the ratio's peak anyway.
    if (cl > 1e-6 && cr > 1e-6 && opening_rad[k] >= options.closed_below_rad) ratios.push_back(std::log(cl / cr));
  }
  if (closed.size() < 3 || open.size() < 3 || ratios.size() < 3)
    throw std::invalid_argument("forceps priors: need at least 3 closed and 3 open samples");
  ForcepsPriors p;
  double m = 0, s = 0;
  for (double r : ratios) m += r;
  m /= static_cast<double>(ratios.size());
  for (double r : ratios) s += (r - m) * (r - m);
  p.log_ratio_mean = m;
  p.log_ratio_sigma = std::max(options.min_sigma, std::sqrt(s / static_cast<double>(ratios.size() - 1)));
  const double n = static_cast<double>(samples.size());
  p.closed = Fit(closed, static_cast<double>(closed.size()) / n, options.min_sigma);
  p.open = Fit(open, static_cast<double>(open.size()) / n, options.min_sigma);
  p.outlier_share = options.outlier_share;
  return p;
}

}  // namespace st::vision
