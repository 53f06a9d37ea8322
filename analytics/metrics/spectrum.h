// Spectra of short real signals for the frequency-domain metrics (tremor share, SPARC).
// Thread-safety: free functions; safe from any thread (each call uses its own FFT plan).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace st::analytics {

// |X(f_k)| for k = 0 .. nfft/2, f_k = k rate_hz / nfft, of x zero-padded to nfft (a power of two >= x.size()).
std::vector<double> MagnitudeSpectrum(const Eigen::VectorXd& x, int nfft);

// The smallest power of two >= n, times 2^extra_levels.
int PaddedLength(Eigen::Index n, int extra_levels);

}  // namespace st::analytics
