// Cohort files: a cohort survives the JSON round trip and scores alike; malformed files name the field.
#include <catch2/catch.hpp>
#include <random>

#include "server/io/cohort_json.h"
#include "server/io/metrics_json.h"

namespace st::server {
namespace {

std::vector<analytics::LabelledTrial> Trials() {
  std::mt19937 rng(11);
  std::normal_distribution<double> spread(1.0, 0.1);
  std::vector<analytics::LabelledTrial> out;
  for (int level = 0; level < 3; ++level)
    for (int i = 0; i < 6; ++i) {
      analytics::LabelledTrial t;
      t.name = std::string(analytics::kSkillLevels[static_cast<std::size_t>(level)]);
      t.name += std::to_string(i);
      t.level = level;
      t.group = 1 + i % 3;
      const double s = 2.5 - 0.75 * level;
      t.metrics = {{"completion_time_s", 60 * s * spread(rng)}, {"path_length_mm", 1000 * s * spread(rng)}, {"sparc", -3 - level * 0.1 * spread(rng)}};
      out.push_back(t);
    }
  return out;
}

TEST_CASE("a cohort round-trips through JSON and scores the same", "[metrics_io]") {
  const auto trials = Trials();
  for (const auto spec : analytics::DefaultCandidates()) {
    analytics::CohortOptions options;
    options.candidates = {spec};
    const auto cohort = analytics::BuildCohort("task", trials, options);
    const auto back = CohortFromJson(nlohmann::json::parse(CohortToJson(cohort).dump()), "c.json");
    for (const auto& t : trials) {
      const auto a = analytics::ScoreTrial(cohort, t.metrics), b = analytics::ScoreTrial(back, t.metrics);
      CHECK(a.level == b.level);
      for (int i = 0; i < 3; ++i) CHECK(a.probabilities[static_cast<std::size_t>(i)] == Approx(b.probabilities[static_cast<std::size_t>(i)]).margin(1e-12));
      CHECK(ToJson(a).dump() == ToJson(b).dump());
    }
  }
}

TEST_CASE("a malformed cohort file names the field", "[metrics_io]") {
  const auto good = CohortToJson(analytics::BuildCohort("task", Trials()));
  auto j = good;
  j.erase("standardizer");
  CHECK_THROWS_WITH(CohortFromJson(j, "c.json"), Catch::Contains("c.json") && Catch::Contains("standardizer"));
  j = good;
  j["model"]["spec"]["kind"] = "svm";
  CHECK_THROWS_WITH(CohortFromJson(j, "c.json"), Catch::Contains("model.spec.kind"));
  j = good;
  j["log_scaled"] = nlohmann::json::array({true});
  CHECK_THROWS_WITH(CohortFromJson(j, "c.json"), Catch::Contains("log_scaled"));
  j = good;
  j["format"] = "other";
  CHECK_THROWS_WITH(CohortFromJson(j, "c.json"), Catch::Contains("format"));
}

}  // namespace
}  // namespace st::server
