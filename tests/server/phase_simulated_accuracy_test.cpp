// The "must show" on simulated cholecystectomies: causal phase accuracy of at least 90 %
// frame-wise (here per second), with the embedded default model and with signatures learned from other
// simulated sessions.
#include <catch2/catch.hpp>

#include "analytics/timeline/cholecystectomy_simulator.h"
#include "analytics/timeline/simulated_accuracy.h"
#include "server/io/procedure_model_io.h"

namespace an = st::analytics;

namespace {

double CausalAccuracy(const an::ProcedureModel& model, std::uint64_t seed, int* seconds_out = nullptr) {
  const auto r = an::SimulatedPhaseAccuracy(model, seed);
  if (seconds_out) *seconds_out = static_cast<int>(r.seconds);
  return r.accuracy();
}

}  // namespace

TEST_CASE("causal phase accuracy on simulated cholecystectomies is at least 90 %", "[timeline][phase]") {
  const an::ProcedureModel model = st::server::DefaultCholecystectomyModel();
  double sum = 0;
  const int runs = 8;
  for (int seed = 1; seed <= runs; ++seed) {
    int seconds = 0;
    const double acc = CausalAccuracy(model, static_cast<std::uint64_t>(seed), &seconds);
    INFO("seed " << seed << ": " << acc * 100 << " % of " << seconds << " s");
    CHECK(acc >= 0.80);  // no single procedure collapses
    sum += acc;
  }
  const double mean = sum / runs;
  INFO("mean accuracy " << mean * 100 << " %");
  CHECK(mean >= 0.90);
}

TEST_CASE("signatures learned from labelled simulated sessions reach 90 % on other sessions", "[timeline][phase]") {
  an::ProcedureModel model = st::server::DefaultCholecystectomyModel();
  for (auto& p : model.phases) p.signature.clear();
  std::vector<an::LabelledStep> steps;
  for (std::uint64_t seed = 100; seed < 104; ++seed) {
    const auto proc = an::SimulateCholecystectomy(model, seed);
    const auto samples = an::RenderSamples(proc, seed);
    // One labelled step per 10 s: the types confirmed in use at any time in it (hysteresis applied).
    an::EventDetector detector;
    std::vector<std::string> in_step;
    std::int64_t step_end = 10000000;
    for (const auto& s : samples) {
      if (s.t_us >= step_end) {
        const auto second = static_cast<std::size_t>(step_end / 1000000) - 5;
        if (second < proc.phase_of_second.size()) steps.push_back({proc.phase_of_second[second], in_step});
        in_step = detector.TypesInUse();
        step_end += 10000000;
      }
      for (const auto& e : detector.Push(s))
        if (e.kind == an::EventKind::kInsertion) in_step.push_back(e.type);
    }
  }
  an::LearnSignatures(steps, &model);
  REQUIRE(model.phases[model.PhaseIndex("CalotTriangleDissection")].signature.at("hook") > 0.7);
  double sum = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) sum += CausalAccuracy(model, seed);
  INFO("mean accuracy " << sum / 6 * 100 << " %");
  CHECK(sum / 6 >= 0.90);
}
