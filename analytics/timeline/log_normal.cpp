#include "analytics/timeline/log_normal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace st::analytics {

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Acklam's rational approximation refined by one Halley step: |error| < 1e-12 on (0, 1).
double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal quantile needs p in (0, 1), got " + std::to_string(p));
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - lo) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double LogNormal::Mean() const { return std::exp(log_mean + log_sd * log_sd / 2); }
double LogNormal::Variance() const {
  const double s2 = log_sd * log_sd;
  return (std::exp(s2) - 1) * std::exp(2 * log_mean + s2);
}
double LogNormal::Median() const { return std::exp(log_mean); }
double LogNormal::Quantile(double p) const { return std::exp(log_mean + log_sd * NormalQuantile(p)); }
double LogNormal::Cdf(double x) const {
  if (x <= 0) return 0.0;
  return NormalCdf((std::log(x) - log_mean) / log_sd);
}

void LogNormal::ResidualMoments(double elapsed, double* mean, double* variance) const {
  const double s = log_sd, mu = log_mean;
  if (elapsed <= 0) {
    *mean = Mean();
    *variance = Variance();
    return;
  }
  const double ld = std::log(elapsed);
  const double survival = NormalCdf((mu - ld) / s);
  if (survival < 1e-9) {
    const double mrl = elapsed * s * s / std::max(ld - mu, 1e-6);
    *mean = mrl;
    *variance = mrl * mrl;
    return;
  }
  const double m1 = std::exp(mu + s * s / 2) * NormalCdf((mu + s * s - ld) / s) / survival;      // E[D | D > d]
  const double m2 = std::exp(2 * mu + 2 * s * s) * NormalCdf((mu + 2 * s * s - ld) / s) / survival;  // E[D^2 | D > d]
  *mean = std::max(m1 - elapsed, 0.0);
  *variance = std::max(m2 - m1 * m1, 0.0);
}

double LogNormal::RawMoment(int k) const { return std::exp(k * log_mean + k * k * log_sd * log_sd / 2); }

void LogNormal::ResidualRawMoments(double elapsed, double raw[3]) const {
  const double s = log_sd, mu = log_mean;
  if (elapsed <= 0) {
    for (int k = 1; k <= 3; ++k) raw[k - 1] = RawMoment(k);
    return;
  }
  const double ld = std::log(elapsed);
  const double survival = NormalCdf((mu - ld) / s);
  if (survival < 1e-9) {
    const double mrl = elapsed * s * s / std::max(ld - mu, 1e-6);
    raw[0] = mrl;
    raw[1] = 2 * mrl * mrl;
    raw[2] = 6 * mrl * mrl * mrl;
    return;
  }
  double m[3];
  for (int k = 1; k <= 3; ++k) m[k - 1] = RawMoment(k) * NormalCdf((mu + k * s * s - ld) / s) / survival;
  const double d = elapsed;
  const double r1 = std::max(m[0] - d, 0.0);
  const double r2 = std::max(m[1] - 2 * d * m[0] + d * d, r1 * r1);
  raw[0] = r1;
  raw[1] = r2;
  raw[2] = std::max(m[2] - 3 * d * m[1] + 3 * d * d * m[0] - d * d * d, 0.0);
}

LogNormal LogNormal::Fit(const std::vector<double>& durations_s, double min_log_sd) {
  if (durations_s.empty()) throw std::invalid_argument("log-normal fit of no durations");
  double sum = 0, sum2 = 0;
  for (double d : durations_s) {
    const double l = std::log(std::max(d, 1.0));
    sum += l;
    sum2 += l * l;
  }
  const double n = static_cast<double>(durations_s.size());
  LogNormal out;
  out.log_mean = sum / n;
  const double var = n > 1 ? std::max(sum2 - n * out.log_mean * out.log_mean, 0.0) / (n - 1) : 0.0;
  out.log_sd = std::max(std::sqrt(var), min_log_sd);
  return out;
}

LogNormal LogNormal::FromMoments(double mean, double variance) {
  if (!(mean > 0)) throw std::invalid_argument("log-normal moment match needs a positive mean, got " + std::to_string(mean));
  LogNormal out;
  const double s2 = std::log1p(std::max(variance, 0.0) / (mean * mean));
  out.log_sd = std::max(std::sqrt(s2), 1e-6);
  out.log_mean = std::log(mean) - s2 / 2;
  return out;
}

}  // namespace st::analytics
