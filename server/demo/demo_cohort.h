// The skills lab's cohort, built when the demo starts: labelled peg-transfer trials of simulated trainees
// at known levels (novice, intermediate, expert skill bands of trainee_motion.h), sampled as the lab's
// cameras sample them, with tracking-sized noise on the tips, their session metrics computed by the
// analytics engine and the cohort learnt from them by analytics/scoring (BuildCohort: reference
// distributions per level and a cross-validated level classifier). Demo sessions are then scored against it.
// Thread-safety: a free function.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"
#include "analytics/scoring/cohort.h"
#include "server/demo/port_script.h"
#include "server/demo/trainee_motion.h"

namespace st::server::demo {

inline constexpr const char* kDemoTask = "peg_transfer";

struct DemoCohortOptions {
  int trials_per_level = 8;
  int transfers = 6;           // as the lab's sessions
  double rate_hz = 5.0;        // as the lab's cameras sample
  double tip_noise_mm = 0.7;   // per-axis sigma, the size of the trackers' tip error
  std::uint64_t seed = 1;
  std::string Check() const;
};

// Samples of a trial as the lab's ports would deliver them, without rendering (ground truth plus noise).
std::vector<analytics::InstrumentSample> TrialSamples(const PegTransferTrial& trial, double rate_hz, double tip_noise_mm,
                                                      std::uint64_t seed);

analytics::Cohort BuildDemoCohort(const DemoCohortOptions& options = {});

}  // namespace st::server::demo
