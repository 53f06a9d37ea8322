// Skill classifiers, cross-validated selection, cohorts and scores on synthetic labelled trials whose
// levels differ by known amounts.
#include <catch2/catch.hpp>
#include <random>

#include "analytics/scoring/cohort.h"

namespace st::analytics {
namespace {

// Trials whose time, path and idle time scale with level (novices 2.5x experts) with 10 % spread, plus a
// metric that carries no skill signal.
std::vector<LabelledTrial> SyntheticTrials(int per_level, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> spread(1.0, 0.1), noise(0.0, 1.0);
  std::vector<LabelledTrial> out;
  const double scale[3] = {2.5, 1.6, 1.0};
  for (int level = 0; level < 3; ++level)
    for (int i = 0; i < per_level; ++i) {
      LabelledTrial t;
      t.name = std::string(kSkillLevels[static_cast<std::size_t>(level)]) + std::to_string(i);
      t.level = level;
      t.group = 1 + i % 3;
      t.metrics = {{"completion_time_s", 60 * scale[level] * spread(rng)},
                   {"path_length_mm", 1200 * scale[level] * spread(rng)},
                   {"idle_time_s", 20 * scale[level] * spread(rng)},
                   {"speed_correlation", 0.3 + 0.1 * noise(rng)}};
      out.push_back(t);
    }
  return out;
}

TEST_CASE("every classifier separates well separated levels and gives probabilities that sum to 1", "[scoring]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.3);
  Eigen::MatrixXd z(60, 2);
  std::vector<int> y;
  for (int i = 0; i < 60; ++i) {
    const int c = i % 3;
    z.row(i) << c + g(rng), -c + g(rng);
    y.push_back(c);
  }
  for (const ModelSpec spec : {ModelSpec{ModelKind::kLda, 0.2}, ModelSpec{ModelKind::kLogistic, 0.01}, ModelSpec{ModelKind::kKnn, 3}}) {
    INFO(spec.name());
    const Model m = FitModel(spec, z, y, 3);
    int correct = 0;
    for (int i = 0; i < 60; ++i) {
      const Eigen::VectorXd p = m.probabilities(z.row(i).transpose());
      CHECK(p.sum() == Approx(1.0));
      correct += m.predict(z.row(i).transpose()) == y[static_cast<std::size_t>(i)];
    }
    CHECK(correct >= 56);  // Bayes error ~2 % (means 1.4 apart, sd 0.3); allow three times that
  }
}

TEST_CASE("a level absent from training gets probability 0", "[scoring]") {
  Eigen::MatrixXd z(6, 1);
  z << -1, -1.1, -0.9, 1, 1.1, 0.9;
  const std::vector<int> y = {0, 0, 0, 2, 2, 2};
  for (const ModelSpec spec : {ModelSpec{ModelKind::kLda, 0.5}, ModelSpec{ModelKind::kLogistic, 0.1}, ModelSpec{ModelKind::kKnn, 1}}) {
    const Model m = FitModel(spec, z, y, 3);
    CHECK(m.probabilities(Eigen::VectorXd::Constant(1, 0.05))[1] == 0.0);
  }
}

TEST_CASE("feature subsets keep the inputs with the largest between-level F", "[scoring]") {
  Eigen::MatrixXd z(6, 3);
  z << 0, 5, -1, 0.1, -5, -1.1, 0.2, 5, -0.9, 1, -5, 1, 1.1, 5, 1.1, 1.2, -5, 0.9;
  const std::vector<int> y = {0, 0, 0, 2, 2, 2};
  const Model m = FitModel({ModelKind::kLda, 0.5, 2}, z, y, 3);
  CHECK(m.selected == std::vector<Eigen::Index>{0, 2});
}

TEST_CASE("a cohort classifies new trials of the levels it learnt and says what to practise", "[scoring]") {
  const Cohort cohort = BuildCohort("synthetic", SyntheticTrials(12, 5));
  CHECK(cohort.features.size() == 4);
  CHECK(cohort.log_scaled == std::vector<bool>{true, true, true, false});
  CHECK(cohort.selection[cohort.chosen].accuracy >= 0.9);
  const auto fresh = SyntheticTrials(6, 99);
  int correct = 0;
  for (const auto& t : fresh) {
    const SkillScore s = ScoreTrial(cohort, t.metrics);
    CHECK(s.probabilities[0] + s.probabilities[1] + s.probabilities[2] == Approx(1.0));
    correct += s.level == kSkillLevels[static_cast<std::size_t>(t.level)];
  }
  CHECK(correct >= 16);  // of 18; the levels are 1.6x apart with 10 % spread
  const SkillScore novice = ScoreTrial(cohort, fresh.front().metrics);
  CHECK(novice.level == "N");
  CHECK(novice.reference_level == "E");
  REQUIRE(novice.practice.size() == 3);
  for (const auto& p : novice.practice) {
    CHECK(p.behind_sd > 3);
    CHECK(p.name != "speed_correlation");  // no direction of skill: never advice
    CHECK_FALSE(p.sentence.empty());
  }
  for (const auto& m : novice.metrics)
    if (m.name == "path_length_mm") CHECK(m.percentile == 100.0);
}

TEST_CASE("a trial lacking a classifier input is scored with the cohort mean and says so", "[scoring]") {
  const Cohort cohort = BuildCohort("synthetic", SyntheticTrials(6, 7));
  const auto s = ScoreTrial(cohort, {{"completion_time_s", 60}, {"path_length_mm", 1200}});
  CHECK(s.imputed == std::vector<std::string>{"idle_time_s", "speed_correlation"});
}

TEST_CASE("a trial at zero on a log-scaled metric counts as below every trainee, not as missing", "[scoring]") {
  const Cohort cohort = BuildCohort("synthetic", SyntheticTrials(6, 7));
  auto metrics = SyntheticTrials(1, 8)[2].metrics;  // an expert-like trial
  for (auto& m : metrics)
    if (m.name == "idle_time_s") m.value = 0;
  const auto s = ScoreTrial(cohort, metrics);
  CHECK(s.imputed.empty());
  CHECK(s.level == "E");
}

TEST_CASE("a cohort needs trials of two levels", "[scoring]") {
  auto trials = SyntheticTrials(4, 1);
  for (auto& t : trials) t.level = 0;
  CHECK_THROWS_WITH(BuildCohort("x", trials), Catch::Contains("2 levels"));
  CHECK_THROWS_AS(BuildCohort("x", {}), std::invalid_argument);
}

}  // namespace
}  // namespace st::analytics
