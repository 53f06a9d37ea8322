// Attention/meditation similarity of an EEG headset's eSense signals (thesis, section 4.2.2):
//   similarity = (1/T) integral | (med(t) - mean(med)) - (att(t) - mean(att)) | dt
// The thesis writes the integral; dividing by the duration T makes sessions of different lengths
// comparable. Unit: eSense points (the signals range 1..100); 0 = the two signals vary together.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <cstdint>
#include <vector>

namespace st::analytics {

struct EegSignals {
  std::vector<std::int64_t> t_us;  // increasing
  std::vector<double> attention, meditation;
};

// Throws std::invalid_argument naming the index of the first bad value (sizes differ, fewer than 2 samples,
// time not increasing, value not finite).
double AttentionMeditationSimilarity(const EegSignals& eeg);

}  // namespace st::analytics
