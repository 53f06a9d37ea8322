// The segment-time optimum is the exact in-sample minimum of the pooled absolute error over predictions
// that depend only on the segment and the seconds spent in it.
#include <catch2/catch.hpp>

#include "analytics/timeline/remaining_ceiling.h"

namespace an = st::analytics;

namespace {

// Phase "x" for 100 s, then "y" for y_s; the procedure ends with "y".
an::AnnotatedProcedure TwoPhase(const std::string& id, double y_s) {
  an::PhaseAnnotation a;
  a.annotator = id;
  a.segments = {{"x", 0, 100}, {"y", 100, 100 + y_s}};
  a.end_s = 100 + y_s;
  return {id, {a}};
}

}  // namespace

TEST_CASE("identical procedures leave no error at the segment-time optimum", "[timeline][remaining]") {
  const std::vector<an::AnnotatedProcedure> procs = {TwoPhase("a", 300), TwoPhase("b", 300), TwoPhase("c", 300)};
  const auto c = an::MeasureRemainingCeilings(procs);
  CHECK(c.seconds == 3 * 401);
  CHECK(c.segment_time_optimum_mae_s == 0.0);
  CHECK(c.in_sample_model_mae_s >= c.segment_time_optimum_mae_s);
}

TEST_CASE("the segment-time optimum pays the spread of the procedures that stand in the same place",
          "[timeline][remaining]") {
  // x at e = 0..99: remaining 200 - e and 400 - e, 200 s apart; y at e = 0..100: 100 - e and 300 - e,
  // 200 s apart; y at e = 101..300: the long procedure alone, no error. 201 cells of 200 s over 602 s.
  const std::vector<an::AnnotatedProcedure> procs = {TwoPhase("short", 100), TwoPhase("long", 300)};
  const auto c = an::MeasureRemainingCeilings(procs);
  CHECK(c.seconds == 201 + 401);
  CHECK(c.segment_time_optimum_mae_s == Approx(201.0 * 200.0 / 602.0));
  CHECK(c.in_sample_model_mae_s >= c.segment_time_optimum_mae_s);
}

TEST_CASE("the segment-time optimum rejects vectors of different lengths", "[timeline][remaining]") {
  CHECK_THROWS_AS(an::SegmentTimeOptimumMae({"x"}, {0.0, 1.0}, {5.0}), std::invalid_argument);
  CHECK(an::SegmentTimeOptimumMae({}, {}, {}) == 0.0);
}
