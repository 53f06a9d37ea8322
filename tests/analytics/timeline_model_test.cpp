// Procedure models learned from annotations, and the log-normal law behind them.
#include <catch2/catch.hpp>

#include <random>

#include "analytics/timeline/procedure_model.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

TEST_CASE("residual moments of a log-normal match numerical integration", "[timeline][model]") {
  const an::LogNormal law{std::log(600.0), 0.5};
  for (double elapsed : {0.0, 300.0, 900.0, 2000.0}) {
    // E[D - d | D > d] and its variance by the trapezoid rule on the density.
    double mass = 0, m1 = 0, m2 = 0;
    const double step = 0.5;
    for (double x = std::max(elapsed, 0.25); x < 40000; x += step) {
      const double z = (std::log(x) - law.log_mean) / law.log_sd;
      const double pdf = std::exp(-z * z / 2) / (x * law.log_sd * std::sqrt(2 * M_PI));
      mass += pdf * step;
      m1 += (x - elapsed) * pdf * step;
      m2 += (x - elapsed) * (x - elapsed) * pdf * step;
    }
    double mean = 0, var = 0;
    law.ResidualMoments(elapsed, &mean, &var);
    CHECK(mean == Approx(m1 / mass).epsilon(0.01));
    CHECK(var == Approx(m2 / mass - (m1 / mass) * (m1 / mass)).epsilon(0.02));
  }
  CHECK(an::NormalQuantile(0.9) == Approx(1.2815516).epsilon(1e-6));
  CHECK(law.Quantile(0.5) == Approx(600.0));
}

TEST_CASE("annotations are normalised: sorted, overlaps clipped, gaps made explicit", "[timeline][model]") {
  an::PhaseAnnotation a;
  a.annotator = "test";
  a.segments = {{"b", 100, 405}, {"a", 10, 101}, {"c", 500, 600}};
  a.end_s = 650;
  const auto segs = an::Normalise(a);
  REQUIRE(segs.size() == 5);  // a, b, gap after b, c, gap after c (video runs on)
  CHECK(segs[0].phase == "a");
  CHECK(segs[0].start_s == 0);
  CHECK(segs[0].end_s == 90);  // clipped at b's start, measured from the first phase start
  CHECK(segs[2].gap);
  CHECK(segs[2].end_s - segs[2].start_s == Approx(95));
  CHECK(segs[4].gap);
  CHECK(an::ProcedureDuration(a) == 640);
  a.segments.clear();
  CHECK_THROWS_AS(an::Normalise(a), std::invalid_argument);
}

TEST_CASE("a model learned from annotations recovers order, presence and duration laws", "[timeline][model]") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0, 1);
  std::vector<an::AnnotatedProcedure> procs;
  for (int i = 0; i < 200; ++i) {
    an::AnnotatedProcedure p;
    p.id = "p" + std::to_string(i);
    an::PhaseAnnotation a;
    double t = 0;
    for (auto [name, median, present] : std::vector<std::tuple<const char*, double, bool>>{
             {"first", 100, true}, {"second", 1000, true}, {"optional", 200, i % 4 != 0}, {"last", 300, true}}) {
      if (!present) continue;
      const double d = median * std::exp(0.4 * z(rng));
      a.segments.push_back({name, t, t + d});
      t += d;
    }
    a.end_s = t;
    p.annotations.push_back(a);
    procs.push_back(p);
  }
  const auto m = an::LearnProcedureModel(procs, "synthetic");
  REQUIRE(m.Check().empty());
  REQUIRE(m.phases.size() == 4);
  CHECK(m.phases[0].name == "first");
  CHECK(m.phases[2].name == "optional");
  CHECK(m.phases[2].presence == Approx(0.75).margin(0.01));
  CHECK(m.phases[1].duration.Median() == Approx(1000).epsilon(0.08));
  CHECK(m.phases[1].duration.log_sd == Approx(0.4).epsilon(0.15));
  CHECK(m.procedure_effect_sd < 0.1);  // durations were drawn independently
  CHECK_THROWS_AS(an::LearnProcedureModel({}, "empty"), std::invalid_argument);
}

TEST_CASE("signatures are learned from labelled steps", "[timeline][model]") {
  auto m = st::testing::ThreePhaseModel();
  std::vector<an::LabelledStep> steps;
  for (int i = 0; i < 100; ++i) steps.push_back({"dissect", i % 10 ? std::vector<std::string>{"grasper", "hook"} : std::vector<std::string>{"grasper"}});
  an::LearnSignatures(steps, &m);
  CHECK(m.phases[1].signature.at("hook") == Approx(0.9).margin(0.01));
  CHECK(m.phases[1].signature.at("grasper") == Approx(1.0).margin(0.01));
  CHECK(m.phases[0].signature.count("hook") == 1);  // untouched phases keep theirs
  steps.push_back({"nonsense", {}});
  CHECK_THROWS_WITH(an::LearnSignatures(steps, &m), Catch::Contains("nonsense"));
}

TEST_CASE("model checks name what is wrong", "[timeline][model]") {
  auto m = st::testing::ThreePhaseModel();
  CHECK(m.Check().empty());
  m.phases[1].presence = 0;
  CHECK_THAT(m.Check(), Catch::Contains("dissect"));
  m = st::testing::ThreePhaseModel();
  m.phases[2].name = "open";
  CHECK_THAT(m.Check(), Catch::Contains("twice"));
}
