// Order statistics and moments of a sample: the figures every evaluation and report prints.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <vector>

namespace st::analytics {

double Mean(const std::vector<double>& values);                // throws std::invalid_argument when empty
double StandardDeviation(const std::vector<double>& values);  // sample (n - 1); 0 for one value
// Linear-interpolated percentile, p in [0, 100] (the "R-7" definition of numpy and Excel).
double Percentile(std::vector<double> values, double p);
inline double Median(const std::vector<double>& values) { return Percentile(values, 50.0); }

}  // namespace st::analytics
