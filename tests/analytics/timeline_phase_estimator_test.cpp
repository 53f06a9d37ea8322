// The HSMM forward filter: recognises phases from instrument types, strictly causally.
#include <catch2/catch.hpp>

#include "analytics/timeline/phase_estimator.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

namespace {
using Types = std::vector<std::string>;
// 10 s steps: open 12 steps (grasper), dissect 60 (grasper + hook, a hook pause every 7th), close 18 (bag).
std::vector<std::pair<int, Types>> Script() {
  std::vector<std::pair<int, Types>> s;
  for (int i = 0; i < 12; ++i) s.push_back({0, {"grasper"}});
  for (int i = 0; i < 60; ++i) s.push_back({1, i % 7 == 3 ? Types{"grasper"} : Types{"grasper", "hook"}});
  for (int i = 0; i < 18; ++i) s.push_back({2, i % 5 == 2 ? Types{"grasper"} : Types{"grasper", "specimen_bag"}});
  return s;
}
}  // namespace

TEST_CASE("the filter follows the phases of a clear instrument script", "[timeline][phase]") {
  const auto m = st::testing::ThreePhaseModel();
  an::PhaseEstimator f(m, {});
  int correct = 0;
  const auto script = Script();
  for (const auto& [truth, types] : script) {
    f.Step(types);
    const auto e = f.Estimate();
    correct += e.phase == truth;
    CHECK(e.confidence >= 1.0 / 3);
    CHECK(e.posterior.size() == 3);
  }
  CHECK(correct >= static_cast<int>(0.9 * script.size()));
  const auto e = f.Estimate();
  CHECK(e.phase == 2);
  CHECK(e.elapsed_in_phase_s == Approx(180).margin(40));
}

TEST_CASE("the estimate at a step does not depend on later observations", "[timeline][phase]") {
  const auto m = st::testing::ThreePhaseModel();
  an::PhaseEstimator a(m, {}), b(m, {});
  const auto script = Script();
  for (std::size_t i = 0; i < script.size(); ++i) {
    a.Step(script[i].second);
    b.Step(i < 40 ? script[i].second : Types{"grasper", "specimen_bag"});  // b's future differs after step 40
    if (i < 40) {
      const auto ea = a.Estimate(), eb = b.Estimate();
      REQUIRE(ea.phase == eb.phase);
      for (std::size_t k = 0; k < ea.posterior.size(); ++k) CHECK(ea.posterior[k] == eb.posterior[k]);
    }
  }
}

TEST_CASE("the filter keeps proper probabilities through a long pause and refuses bad options", "[timeline][phase]") {
  const auto m = st::testing::ThreePhaseModel();
  an::PhaseEstimator f(m, {});
  for (int i = 0; i < 2000; ++i) f.Step(i < 10 ? Types{"grasper"} : Types{});
  const auto e = f.Estimate();
  double sum = 0;
  for (double p : e.posterior) sum += p;
  CHECK(sum == Approx(1.0));
  an::PhaseEstimatorOptions bad;
  bad.step_s = 0;
  CHECK_THROWS_WITH(an::PhaseEstimator(m, bad), Catch::Contains("step_s"));
}
