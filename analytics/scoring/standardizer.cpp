#include "analytics/scoring/standardizer.h"

#include <cmath>
#include <stdexcept>

namespace st::analytics {

Standardizer Standardizer::Fit(const Eigen::MatrixXd& x) {
  if (x.rows() == 0) throw std::invalid_argument("standardizer: no training vectors");
  Standardizer s;
  s.mean = x.colwise().mean().transpose();
  s.sd.resize(x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const double var = x.rows() > 1 ? (x.col(j).array() - s.mean[j]).square().sum() / static_cast<double>(x.rows() - 1) : 0.0;
    s.sd[j] = var > 1e-24 ? std::sqrt(var) : 1.0;
  }
  return s;
}

Eigen::VectorXd Standardizer::apply(const Eigen::VectorXd& x) const {
  if (x.size() != mean.size()) throw std::invalid_argument("standardizer: vector has the wrong length");
  return ((x - mean).array() / sd.array()).matrix();
}

Eigen::MatrixXd Standardizer::apply_rows(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd z(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) z.row(i) = apply(x.row(i).transpose()).transpose();
  return z;
}

}  // namespace st::analytics
