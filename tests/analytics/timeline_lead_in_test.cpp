// A procedure may start before its first phase (PhaseAnnotation::start_s, `eval phases --origin video`):
// the time before it is a lead-in segment, learned as its own law and predicted as its residual plus
// every phase still to come.
#include <catch2/catch.hpp>
#include <cmath>

#include "analytics/timeline/phase_replay.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

namespace {

an::PhaseAnnotation WithLeadIn(double lead_in_s) {
  an::PhaseAnnotation a;
  a.annotator = "lead-in";
  a.segments = {{"a", lead_in_s, lead_in_s + 100}, {"b", lead_in_s + 100, lead_in_s + 400}};
  a.end_s = lead_in_s + 400;
  a.start_s = 0.0;
  return a;
}

}  // namespace

TEST_CASE("a procedure starting before its first phase opens with a lead-in", "[timeline][model]") {
  auto a = WithLeadIn(50);
  const auto segs = an::Normalise(a);
  REQUIRE(segs.size() == 3);
  CHECK(segs[0].phase.empty());
  CHECK(segs[0].gap);
  CHECK(segs[0].end_s == 50);
  CHECK(segs[1].phase == "a");
  CHECK(segs[1].start_s == 50);  // measured from the procedure start, not the first phase
  CHECK(an::ProcedureDuration(a) == 450);
  a.start_s = -1.0;  // the default: the procedure starts with its first phase
  CHECK(an::Normalise(a).front().phase == "a");
  CHECK(an::ProcedureDuration(a) == 400);
}

TEST_CASE("the lead-in is learned and predicted as its residual plus every phase", "[timeline][remaining]") {
  std::vector<an::AnnotatedProcedure> procs;
  for (double lead : {40.0, 60.0, 80.0}) procs.push_back({std::to_string(lead), {WithLeadIn(lead)}});
  procs.push_back({"none", {WithLeadIn(0.0)}});  // starts with its first phase: no lead-in
  const auto m = an::LearnProcedureModel(procs, "lead");
  REQUIRE(m.Check().empty());
  REQUIRE(m.phases.size() == 2);  // the lead-in is no phase
  CHECK(m.lead_in_presence == Approx(0.75));
  CHECK(std::exp(m.lead_in.log_mean) == Approx(60).epsilon(0.05));
  CHECK(m.total.Median() > 400);  // totals run from the procedure start

  an::TimelinePosition pos;
  pos.in_gap = true;  // phase -1: in the lead-in
  pos.elapsed_in_segment_s = pos.elapsed_total_s = 0;
  const auto mom = an::PredictRemainingMoments(m, pos);
  CHECK(mom.mean_s == Approx(m.lead_in.Mean() + m.phases[0].duration.Mean() + m.phases[1].duration.Mean()));

  an::ProcedureModel none = m;
  none.lead_in_presence = 0;  // a model without a lead-in falls back to the total's residual
  CHECK(an::PredictRemainingMoments(none, pos).mean_s == Approx(none.total.Mean()));

  const auto r = an::ReplayAnnotation(m, WithLeadIn(60));
  REQUIRE(r.segment.size() == 461);
  CHECK(r.segment.front() == "lead-in");
  CHECK(r.segment[60] == "a");
  CHECK(r.true_remaining_s.front() == 460);
}
