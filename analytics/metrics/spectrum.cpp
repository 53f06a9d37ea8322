#include "analytics/metrics/spectrum.h"

#include <unsupported/Eigen/FFT>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace st::analytics {

int PaddedLength(Eigen::Index n, int extra_levels) {
  int p = 1;
  while (p < n) p *= 2;
  return p << extra_levels;
}

std::vector<double> MagnitudeSpectrum(const Eigen::VectorXd& x, int nfft) {
  if (nfft < x.size() || nfft <= 0 || (nfft & (nfft - 1)) != 0)
    throw std::invalid_argument("FFT length must be a power of two >= the signal, got " + std::to_string(nfft));
  thread_local std::vector<double> in;
  in.assign(static_cast<std::size_t>(nfft), 0.0);
  for (Eigen::Index i = 0; i < x.size(); ++i) in[static_cast<std::size_t>(i)] = x[i];
  // One FFT object per thread: it caches its plans (twiddle factors) per length.
  thread_local Eigen::FFT<double> fft = [] {
    Eigen::FFT<double> f;
    f.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    return f;
  }();
  thread_local std::vector<std::complex<double>> out;
  fft.fwd(out, in);
  std::vector<double> mag(static_cast<std::size_t>(nfft / 2 + 1));
  for (std::size_t k = 0; k < mag.size() && k < out.size(); ++k) mag[k] = std::sqrt(std::norm(out[k]));  // std::abs calls hypot, 5x slower
  return mag;
}

}  // namespace st::analytics
