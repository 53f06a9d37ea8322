// Per-feature standardisation z = (x - mean) / sd, learnt from training vectors. A feature with zero spread
// keeps sd = 1 so that it contributes nothing instead of dividing by zero.
// Thread-safety: immutable after Fit; safe from any thread.
#pragma once
#include <Eigen/Core>

namespace st::analytics {

struct Standardizer {
  Eigen::VectorXd mean, sd;
  static Standardizer Fit(const Eigen::MatrixXd& x);  // rows are samples; throws on no rows
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd apply_rows(const Eigen::MatrixXd& x) const;
};

}  // namespace st::analytics
