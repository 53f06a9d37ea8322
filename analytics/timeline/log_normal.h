// The log-normal duration law used for phase and gap durations: its moments, quantiles and the
// moments of the time still to go once a duration has already lasted d seconds.
//
// D ~ LogNormal(mu, s):  ln D ~ N(mu, s^2).
//   E[D^k 1{D > d}] = exp(k mu + k^2 s^2 / 2) Phi((mu + k s^2 - ln d) / s)
//   so with S(d) = Phi((mu - ln d) / s) the residual R = D - d | D > d has
//   E[R] = E[D 1{D>d}] / S(d) - d and E[R^2] = E[D^2 1{D>d}] / S(d) - 2 d E[D | D > d] + d^2.
//   Far in the tail (S(d) below 1e-9) the ratio is numerically void; the asymptotic mean residual
//   life d s^2 / (ln d - mu) is used instead (with the same value as standard deviation).
//   Third moment: E[R^3] = M3 - 3 d M2 + 3 d^2 M1 - d^3 with M_k = E[D^k 1{D>d}] / S(d).
// Thread-safety: a plain value; its methods are const.
#pragma once
#include <vector>

namespace st::analytics {

double NormalCdf(double z);
double NormalQuantile(double p);  // p in (0, 1); throws std::invalid_argument outside

struct LogNormal {
  double log_mean = 0.0;  // mu, of ln(seconds)
  double log_sd = 1.0;    // s > 0

  double Mean() const;
  double Variance() const;
  double Median() const;
  double Quantile(double p) const;  // p in (0, 1)
  double Cdf(double x) const;
  // Mean and variance of the time still to go after `elapsed` seconds, given that it has not ended.
  void ResidualMoments(double elapsed, double* mean, double* variance) const;
  // Raw moments E[R], E[R^2], E[R^3] of that residual (the same tail rule: exponential moments there).
  void ResidualRawMoments(double elapsed, double raw[3]) const;
  double RawMoment(int k) const;  // E[D^k] = exp(k mu + k^2 s^2 / 2)

  // Maximum-likelihood fit of positive durations (values below 1 s are taken as 1 s); the spread is
  // floored at min_log_sd because a handful of samples understates it. Throws when empty.
  static LogNormal Fit(const std::vector<double>& durations_s, double min_log_sd = 0.15);
  // The log-normal with this mean and variance (Fenton-Wilkinson moment matching).
  static LogNormal FromMoments(double mean, double variance);
};

}  // namespace st::analytics
