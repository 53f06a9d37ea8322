// Remaining-time prediction from the current phase and elapsed time.
#include <catch2/catch.hpp>

#include "analytics/timeline/phase_replay.h"
#include "analytics/timeline/remaining_time.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

namespace {
an::TimelinePosition At(int phase, double in_phase_s, std::vector<int> visited) {
  an::TimelinePosition p;
  p.phase = phase;
  p.elapsed_in_segment_s = in_phase_s;
  p.visited = std::move(visited);
  return p;
}
}  // namespace

TEST_CASE("remaining time adds the current residual to the phases still to come", "[timeline][remaining]") {
  const auto m = st::testing::ThreePhaseModel();
  const auto start = an::PredictRemaining(m, At(0, 0, {0}));
  const auto mid = an::PredictRemaining(m, At(1, 300, {0, 1}));
  const auto last = an::PredictRemaining(m, At(2, 60, {0, 1, 2}));
  // Means: 120+600+180 (x e^{s^2/2}) at the start; in the last phase only its residual is left.
  CHECK(start.mean_s == Approx((120 + 600 + 180) * std::exp(0.045)).epsilon(0.01));
  CHECK(start.median_s > mid.median_s);
  CHECK(mid.median_s > last.median_s);
  CHECK(last.median_s == Approx(125).margin(25));
  for (const auto& r : {start, mid, last}) {
    CHECK(r.low_s < r.median_s);
    CHECK(r.median_s < r.high_s);
  }
}

TEST_CASE("a phase running long raises the prediction, and a slow procedure slows the rest", "[timeline][remaining]") {
  auto m = st::testing::ThreePhaseModel();
  const double usual = an::PredictRemaining(m, At(1, 100, {0, 1})).median_s;
  const double stuck = an::PredictRemaining(m, At(1, 1200, {0, 1})).median_s;
  CHECK(stuck > 180);  // still has the whole "close" phase to go
  CHECK(stuck < usual);
  m.procedure_effect_sd = 0.3;
  auto slow = At(1, 100, {0, 1});
  slow.completed = {{0, 300}};  // "open" took 2.5x its median
  auto quick = At(1, 100, {0, 1});
  quick.completed = {{0, 60}};
  CHECK(an::PredictRemaining(m, slow).median_s > an::PredictRemaining(m, quick).median_s * 1.2);
}

TEST_CASE("replaying an annotation scores every second against the truth and the baseline", "[timeline][remaining]") {
  const auto m = st::testing::ThreePhaseModel();
  an::PhaseAnnotation a;
  a.segments = {{"open", 0, 120}, {"dissect", 120, 720}, {"close", 720, 900}};
  a.end_s = 900;
  const auto r = an::ReplayAnnotation(m, a);
  REQUIRE(r.abs_error_s.size() == 901);
  CHECK(r.phase_starts.size() == 3);
  CHECK(r.alert_counts.at("procedure_started") == 1);
  CHECK(r.alert_counts.at("procedure_ended") == 1);
  CHECK(r.alert_counts.count("phase_overrun") == 0);
  CHECK(r.alert_counts.count("phase_out_of_order") == 0);
  double e = 0, b = 0;
  for (std::size_t i = 0; i < r.abs_error_s.size(); ++i) e += r.abs_error_s[i], b += r.baseline_abs_error_s[i];
  CHECK(e / 901 < 100);      // a typical procedure is predicted within a couple of minutes
  CHECK(b / 901 == Approx(30).margin(1));  // the baseline is off by |930 - 900| until the end
}
