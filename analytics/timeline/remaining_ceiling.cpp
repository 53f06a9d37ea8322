#include "analytics/timeline/remaining_ceiling.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace st::analytics {

double SegmentTimeOptimumMae(const std::vector<std::string>& segment, const std::vector<double>& in_segment_s,
                             const std::vector<double>& true_remaining_s) {
  if (segment.size() != in_segment_s.size() || segment.size() != true_remaining_s.size())
    throw std::invalid_argument("segment-time optimum needs one segment, time in segment and truth per second");
  if (segment.empty()) return 0.0;
  std::map<std::pair<std::string, long long>, std::vector<double>> cells;
  for (std::size_t i = 0; i < segment.size(); ++i)
    cells[{segment[i], static_cast<long long>(std::floor(in_segment_s[i]))}].push_back(true_remaining_s[i]);
  double sum = 0;
  for (auto& [key, r] : cells) {
    // Any point between the two middle values is a median; the lower one serves.
    const auto mid = r.begin() + static_cast<std::ptrdiff_t>((r.size() - 1) / 2);
    std::nth_element(r.begin(), mid, r.end());
    const double median = *mid;
    for (double x : r) sum += std::abs(x - median);
  }
  return sum / static_cast<double>(segment.size());
}

RemainingCeilings MeasureRemainingCeilings(const std::vector<AnnotatedProcedure>& procs, const ReplayOptions& options,
                                           const ModelLearningOptions& learning,
                                           const PaceSelectionOptions& selection) {
  const ProcedureModel model = LearnValidatedModel(procs, "in_sample", learning, options, selection).model;
  std::vector<std::string> segment;
  std::vector<double> in_segment, truth;
  double err = 0;
  for (const auto& proc : procs)
    for (const auto& ann : proc.annotations) {
      const ReplayResult r = ReplayAnnotation(model, ann, options);
      for (double e : r.abs_error_s) err += e;
      segment.insert(segment.end(), r.segment.begin(), r.segment.end());
      in_segment.insert(in_segment.end(), r.in_segment_s.begin(), r.in_segment_s.end());
      truth.insert(truth.end(), r.true_remaining_s.begin(), r.true_remaining_s.end());
    }
  RemainingCeilings out;
  out.seconds = static_cast<long long>(segment.size());
  if (out.seconds == 0) return out;
  out.in_sample_model_mae_s = err / static_cast<double>(out.seconds);
  out.segment_time_optimum_mae_s = SegmentTimeOptimumMae(segment, in_segment, truth);
  return out;
}

}  // namespace st::analytics
