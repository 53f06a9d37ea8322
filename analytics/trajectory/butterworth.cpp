#include "analytics/trajectory/butterworth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace st::analytics {

namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

Biquad Design(double cutoff_hz, double rate_hz) {
  if (!(rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < rate_hz / 2))
    throw std::invalid_argument("low-pass cut-off must be in (0, rate/2): cut-off " + std::to_string(cutoff_hz) +
                                " Hz at " + std::to_string(rate_hz) + " Hz");
  const double k = std::tan(std::numbers::pi * cutoff_hz / rate_hz);
  const double n = 1.0 + std::numbers::sqrt2 * k + k * k;
  Biquad f{};
  f.b0 = k * k / n;
  f.b1 = 2 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2 * (k * k - 1) / n;
  f.a2 = (1 - std::numbers::sqrt2 * k + k * k) / n;
  return f;
}

// One pass in direct form II transposed, started in the steady state of its first input value.
void Pass(const Biquad& f, std::vector<double>& x) {
  const double x0 = x.front();
  double z2 = (f.b2 - f.a2) * x0;
  double z1 = (f.b1 - f.a1) * x0 + z2;
  for (double& v : x) {
    const double in = v;
    const double y = f.b0 * in + z1;
    z1 = f.b1 * in - f.a1 * y + z2;
    z2 = f.b2 * in - f.a2 * y;
    v = y;
  }
}

}  // namespace

Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff_hz, double rate_hz) {
  const Biquad f = Design(cutoff_hz, rate_hz);
  const Eigen::Index n = x.size();
  if (n < 3) return x;
  // Pad by six periods of the cut-off: the start-up transient of a ramp decays below 1e-9 of its slope.
  const Eigen::Index pad = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(std::ceil(6.0 * rate_hz / cutoff_hz)) + 6);
  std::vector<double> buf(static_cast<std::size_t>(n + 2 * pad));
  for (Eigen::Index i = 0; i < pad; ++i) buf[static_cast<std::size_t>(i)] = 2 * x[0] - x[pad - i];
  for (Eigen::Index i = 0; i < n; ++i) buf[static_cast<std::size_t>(pad + i)] = x[i];
  for (Eigen::Index i = 0; i < pad; ++i) buf[static_cast<std::size_t>(pad + n + i)] = 2 * x[n - 1] - x[n - 2 - i];
  Pass(f, buf);
  std::reverse(buf.begin(), buf.end());
  Pass(f, buf);
  std::reverse(buf.begin(), buf.end());
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y[i] = buf[static_cast<std::size_t>(pad + i)];
  return y;
}

Eigen::Matrix3Xd ZeroPhaseLowPass(const Eigen::Matrix3Xd& x, double cutoff_hz, double rate_hz) {
  Eigen::Matrix3Xd y(3, x.cols());
  for (int r = 0; r < 3; ++r) y.row(r) = ZeroPhaseLowPass(Eigen::VectorXd(x.row(r).transpose()), cutoff_hz, rate_hz).transpose();
  return y;
}

}  // namespace st::analytics
