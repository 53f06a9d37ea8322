#include "server/demo/demo_cohort.h"

#include <random>
#include <stdexcept>

#include "analytics/metrics/session_metrics.h"
#include "server/demo/demo_world.h"

namespace st::server::demo {

std::string DemoCohortOptions::Check() const {
  if (trials_per_level < 2) return "trials_per_level must be >= 2";
  if (transfers < 1) return "transfers must be >= 1";
  if (!(rate_hz >= 2 && rate_hz <= 100)) return "rate_hz must be in [2, 100]";
  if (!(tip_noise_mm >= 0)) return "tip_noise_mm must be >= 0";
  return "";
}

std::vector<analytics::InstrumentSample> TrialSamples(const PegTransferTrial& trial, double rate_hz, double tip_noise_mm,
                                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, tip_noise_mm);
  const auto ports = SkillsLabPorts();
  const auto catalog = DemoInstrumentCatalog();
  const auto& left = FindInstrument(catalog, kLabLeftCode);
  const auto& right = FindInstrument(catalog, kLabRightCode);
  std::vector<analytics::InstrumentSample> out;
  const auto end_us = std::max(trial.left.end_us(), trial.right.end_us());
  for (std::int64_t n = 0;; ++n) {
    const auto t_us = static_cast<std::int64_t>(static_cast<double>(n) / rate_hz * 1e6);
    if (t_us > end_us) break;
    for (int hand = 0; hand < 2; ++hand) {
      const auto& instrument = hand == 0 ? left : right;
      const TrainingPortScript script(ports[static_cast<std::size_t>(hand)], hand == 0 ? trial.left : trial.right, instrument, end_us);
      const PortState state = script.at(t_us);
      analytics::InstrumentSample s;
      s.t_us = t_us;
      s.port = ports[static_cast<std::size_t>(hand)].port;
      s.code = instrument.code_text();
      s.instrument = instrument.name;
      s.type = instrument.type;
      s.insertion_mm = state.instrument->insertion_mm;
      s.tilt_deg = 0;
      s.roll_deg = state.instrument->roll_rad * 180 / M_PI;
      s.tip_in_room_mm = state.tip_in_room() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      s.confidence = 1.0;
      out.push_back(s);
    }
  }
  return out;
}

analytics::Cohort BuildDemoCohort(const DemoCohortOptions& options) {
  if (const auto why = options.Check(); !why.empty()) throw std::invalid_argument("DemoCohortOptions: " + why);
  // Skill bands of the three levels, with gaps between them as between labelled groups of real cohorts.
  const double bands[3][2] = {{0.0, 0.3}, {0.4, 0.65}, {0.75, 1.0}};
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto ports = SkillsLabPorts();
  std::vector<analytics::LabelledTrial> trials;
  for (int level = 0; level < 3; ++level)
    for (int k = 0; k < options.trials_per_level; ++k) {
      const double skill = bands[level][0] + (bands[level][1] - bands[level][0]) * uni(rng);
      const std::uint64_t seed = rng();
      const auto trial = SimulatePegTransfer(skill, options.transfers, ports[0], ports[1], seed);
      analytics::LabelledTrial t;
      t.name = std::string(analytics::kSkillLevels[static_cast<std::size_t>(level)]) + "_" + std::to_string(k + 1);
      t.level = level;
      t.metrics = analytics::ComputeSessionMetrics(TrialSamples(trial, options.rate_hz, options.tip_noise_mm, seed + 1)).summary;
      trials.push_back(std::move(t));
    }
  return analytics::BuildCohort(kDemoTask, trials);
}

}  // namespace st::server::demo
