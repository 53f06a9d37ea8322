// The alternative remaining-time predictions (empirical outcomes, correlated phases, kernel laws) and the
// three-moment summary, each on procedures built so that its one idea must show.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analytics/timeline/empirical_remaining.h"
#include "analytics/timeline/remaining_time.h"

namespace an = st::analytics;

namespace {

// Procedures of two phases "a" then "b"; `durations` gives (a, b) seconds per procedure.
std::vector<an::AnnotatedProcedure> TwoPhase(const std::vector<std::pair<double, double>>& durations) {
  std::vector<an::AnnotatedProcedure> procs;
  for (std::size_t i = 0; i < durations.size(); ++i) {
    an::PhaseAnnotation ann;
    ann.segments = {{"a", 0, durations[i].first}, {"b", durations[i].first, durations[i].first + durations[i].second}};
    ann.end_s = durations[i].first + durations[i].second;
    procs.push_back({std::to_string(i), {ann}});
  }
  return procs;
}

an::TimelinePosition In(int phase, double in_phase_s, std::vector<std::pair<int, double>> completed = {}) {
  an::TimelinePosition p;
  p.phase = phase;
  p.elapsed_in_segment_s = in_phase_s;
  for (const auto& [k, s] : completed) p.visited.push_back(k);
  p.visited.push_back(phase);
  p.completed = std::move(completed);
  return p;
}

// "a" lasts 300 s or 1200 s (half each); "b" 600 s when "a" was short, 100 s when it was long.
std::vector<an::AnnotatedProcedure> Bimodal() {
  std::vector<std::pair<double, double>> d;
  for (int i = 0; i < 20; ++i) d.push_back(i % 2 ? std::make_pair(1200.0 + i, 100.0) : std::make_pair(300.0 + i, 600.0));
  return TwoPhase(d);
}

}  // namespace

TEST_CASE("the empirical prediction conditions the learned outcomes on the time spent", "[timeline][remaining]") {
  auto m = an::LearnProcedureModel(Bimodal(), "bimodal");
  REQUIRE(m.phases.at(0).outcomes.size() == 20);
  m.empirical_remaining = true;
  // 400 s into "a": only the long occurrences survive, each with ~800 s of "a" left and 100 s of "b".
  const auto late = an::PredictRemainingEmpirical(m, In(0, 400));
  REQUIRE(late.has_value());
  CHECK(late->time.median_s == Approx(1210 - 400 + 100).margin(30));
  // At the start every outcome counts: the median lies between the two kinds' totals.
  const auto start = an::PredictRemaining(m, In(0, 0));
  CHECK(start.median_s > 300 + 600 - 30);
  CHECK(start.median_s < 1200 + 100 + 30);
  CHECK(start.low_s <= start.median_s);
  CHECK(start.high_s >= start.median_s);
  // A hand-written model has no outcomes: no empirical prediction, the log-normal sum serves.
  an::ProcedureModel hand = m;
  for (auto& p : hand.phases) p.outcomes.clear();
  CHECK_FALSE(an::PredictRemainingEmpirical(hand, In(0, 400)).has_value());
  CHECK(an::PredictRemaining(hand, In(0, 400)).median_s > 0);
}

TEST_CASE("correlated phases condition the phases to come on the completed ones", "[timeline][remaining]") {
  // "b" lasts twice as long as "a", whose log spread is 0.5: correlation 1 in log durations.
  std::mt19937 rng(7);
  std::normal_distribution<double> z(0.0, 0.5);
  std::vector<std::pair<double, double>> d;
  for (int i = 0; i < 30; ++i) {
    const double a = 300 * std::exp(z(rng));
    d.emplace_back(a, 2 * a);
  }
  auto m = an::LearnProcedureModel(TwoPhase(d), "correlated");
  m.procedure_effect_sd = 0.0;  // the one-factor pace effect would see the co-variation too
  REQUIRE(m.log_correlation.size() == 2);
  CHECK(m.log_correlation[0][1] > 0.9);
  CHECK(m.Check().empty());
  // Just entered "b" after a short or a long "a".
  const auto quick = In(1, 0, {{0, 150}}), slow = In(1, 0, {{0, 600}});
  const double independent_quick = an::PredictRemaining(m, quick).median_s;
  CHECK(independent_quick == Approx(an::PredictRemaining(m, slow).median_s));
  m.correlation_weight = 1.0;
  CHECK(an::PredictRemaining(m, quick).median_s == Approx(300).epsilon(0.2));
  CHECK(an::PredictRemaining(m, slow).median_s == Approx(1200).epsilon(0.2));
  m.correlation_weight = 2.0;
  CHECK_FALSE(m.Check().empty());
}

TEST_CASE("kernel laws see the second mode a single log-normal smooths away", "[timeline][remaining]") {
  auto m = an::LearnProcedureModel(Bimodal(), "bimodal");
  // 600 s into "a": past the short mode. The kernel mixture keeps only the long mode's ~600 s left of
  // "a" (+ "b"); the single log-normal of both modes expects far less.
  const double single = an::ParametricRemainingMoments(m, In(0, 600)).mean_s;
  m.kernel_bandwidth_scale = 1.0;
  const double kernel = an::ParametricRemainingMoments(m, In(0, 600)).mean_s;
  // At least the long mode's 600 s of "a" and the shortest "b"; at most its wide kernel's mean residual
  // (bandwidth ~0.4 in log units: ~1300 - 600 s) and the longest "b".
  INFO("single " << single << " kernel " << kernel);
  CHECK(kernel > 600 + 100);
  CHECK(kernel < 1350 - 600 + 700);
  CHECK(kernel > single + 100);
}

TEST_CASE("the three-moment summary of a single log-normal is that log-normal", "[timeline][remaining]") {
  const an::LogNormal d{std::log(900.0), 0.6};
  double raw[3];
  d.ResidualRawMoments(0.0, raw);
  an::RemainingMoments mom;
  mom.mean_s = raw[0];
  mom.variance_s2 = raw[1] - raw[0] * raw[0];
  mom.third_s3 = raw[2] - 3 * raw[1] * raw[0] + 2 * raw[0] * raw[0] * raw[0];
  an::RemainingTimeOptions o;
  o.match_skewness = true;
  const auto r = an::SummariseRemaining(mom, o);
  CHECK(r.median_s == Approx(900).epsilon(1e-3));
  CHECK(r.low_s == Approx(d.Quantile(0.1)).epsilon(1e-3));
  CHECK(r.high_s == Approx(d.Quantile(0.9)).epsilon(1e-3));
}
