// THE entry point for a session's dexterity metrics: from the InstrumentSample stream of a session (or
// from tracks an importer built) to per-instrument metrics, two-handed measures and the flat summary that
// reports, cohorts and skill scores use. The service calls ComputeSessionMetrics on a session's samples,
// then ScoreTrial (analytics/scoring/scorer.h) with a cohort.
//
// Summary: extensive measures are summed over instruments (completion_time_s is the session span from the
// first to the last observation of any instrument; path, depth, angular and gripper travel, sub-movements
// and idle time are sums); economy of motion and mean speed are path- and time-ratios of the sums; peak
// speed is the maximum; the other intensive measures are means weighted by tracked time. Bimanual measures
// are those of the two ports tracked longest. A value that cannot be computed (no axis, no gripper, no
// second hand, no EEG) is absent from the summary. Grasps (grasp.h) are counted and timed per instrument
// that reports its jaw opening, and summed.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analytics/metrics/attention.h"
#include "analytics/metrics/bimanual.h"
#include "analytics/metrics/grasp.h"
#include "analytics/metrics/instrument_metrics.h"
#include "analytics/samples/instrument_sample.h"
#include "analytics/trajectory/track.h"
#include "analytics/trajectory/trajectory.h"

namespace st::analytics {

struct SessionMetricsOptions {
  TrajectoryOptions trajectory;
  MetricsOptions metrics;
  GraspOptions grasp;
  // Instruments are independent: up to this many are processed at once on their own threads (0: one per
  // hardware thread). Results do not depend on it.
  int max_threads = 0;
  std::string Check() const;
};

struct NamedValue {
  std::string name;  // a MetricCatalog() name
  double value = 0;
};

struct SessionMetrics {
  std::vector<InstrumentMetrics> instruments;
  std::optional<BimanualMetrics> bimanual;
  std::optional<double> attention_meditation_similarity;
  std::vector<NamedValue> summary;  // in MetricCatalog() order, finite values only
  std::optional<double> find(const std::string& name) const;
};

// Metrics of a session from its samples (any order of ports; time non-decreasing within a port). Throws
// std::invalid_argument for broken input (time going backwards, bad options, bad EEG).
SessionMetrics ComputeSessionMetrics(const std::vector<InstrumentSample>& samples, const SessionMetricsOptions& options = {},
                                     const std::optional<EegSignals>& eeg = std::nullopt);

// The same from tracks built by an importer.
SessionMetrics ComputeSessionMetrics(const std::vector<InstrumentTrack>& tracks, const SessionMetricsOptions& options = {},
                                     const std::optional<EegSignals>& eeg = std::nullopt);

}  // namespace st::analytics
