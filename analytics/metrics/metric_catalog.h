// The session-level metrics that reports, cohorts and scores use, in one table: name, unit, which way is
// better, and what to practise when a trainee is behind experts on it. Formulas: instrument_metrics.h,
// bimanual.h, attention.h and grasp.h (grasps and grasp_time_s are not yet in the session summary);
// session_metrics.h says how instruments are combined.
// Thread-safety: constant data; safe from any thread.
#pragma once
#include <string>
#include <vector>

namespace st::analytics {

enum class Better { kLower, kHigher, kNeither };

struct MetricInfo {
  std::string name;     // JSON key, e.g. "path_length_mm"
  std::string unit;     // "mm", "s", "1"
  Better better;        // direction of skill; kNeither is not used for advice
  std::string label;    // short human name, e.g. "path length"
  std::string advice;   // what to practise when behind
  // Whether skill cohorts use it as a feature (analytics/scoring/cohort.h). A metric enters cohorts once
  // labelled data show it helps: the grasp counts lowered JIGSAWS leave-one-supertrial-out accuracy on
  // Needle_Passing from 0.9 to 0.8, so they are reported but not scored.
  bool cohort_feature = true;
};

const std::vector<MetricInfo>& MetricCatalog();
// nullptr when the name is not in the catalogue.
const MetricInfo* FindMetric(const std::string& name);

}  // namespace st::analytics
