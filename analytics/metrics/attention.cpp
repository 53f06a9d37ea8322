#include "analytics/metrics/attention.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace st::analytics {

double AttentionMeditationSimilarity(const EegSignals& eeg) {
  const std::size_t n = eeg.t_us.size();
  if (eeg.attention.size() != n || eeg.meditation.size() != n)
    throw std::invalid_argument("EEG signals: time, attention and meditation differ in length");
  if (n < 2) throw std::invalid_argument("EEG signals: need at least 2 samples, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(eeg.attention[i]) || !std::isfinite(eeg.meditation[i]))
      throw std::invalid_argument("EEG signals: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && eeg.t_us[i] <= eeg.t_us[i - 1])
      throw std::invalid_argument("EEG signals: time does not increase at sample " + std::to_string(i));
  }
  // Time-weighted means and integral by the trapezoid rule, so irregular sampling is handled.
  double t_total = 0, att = 0, med = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double dt = static_cast<double>(eeg.t_us[i] - eeg.t_us[i - 1]) * 1e-6;
    t_total += dt;
    att += 0.5 * (eeg.attention[i] + eeg.attention[i - 1]) * dt;
    med += 0.5 * (eeg.meditation[i] + eeg.meditation[i - 1]) * dt;
  }
  att /= t_total;
  med /= t_total;
  double integral = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double dt = static_cast<double>(eeg.t_us[i] - eeg.t_us[i - 1]) * 1e-6;
    const double d0 = std::fabs((eeg.meditation[i - 1] - med) - (eeg.attention[i - 1] - att));
    const double d1 = std::fabs((eeg.meditation[i] - med) - (eeg.attention[i] - att));
    integral += 0.5 * (d0 + d1) * dt;
  }
  return integral / t_total;
}

}  // namespace st::analytics
