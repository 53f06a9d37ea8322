// FLS proficiency rules and the normalised task score (issue 7, "FLS").
#include <catch2/catch.hpp>

#include "analytics/fls/fls.h"

namespace st::analytics {
namespace {

FlsTask PatternCut() {  // the published figures of ../shared/data/fls for pattern cutting
  FlsTask t;
  t.name = "pattern_cut";
  t.proficiency_time_s = 98;
  t.rule = ParseFlsRepetitionRule("2 consecutive");
  t.mean_time_pgy5_s = 139;
  t.sd_time_pgy5_s = 54;
  return t;
}

FlsTask PegTransfer() {
  FlsTask t;
  t.name = "peg_transfer";
  t.proficiency_time_s = 48;
  t.rule = ParseFlsRepetitionRule("2 consecutive + 10 nonconsecutive");
  t.mean_time_pgy5_s = 84;
  t.sd_time_pgy5_s = 31;
  t.max_time_s = 300;
  return t;
}

TEST_CASE("FLS repetition rules parse as published and reject anything else", "[fls]") {
  CHECK(ParseFlsRepetitionRule("2 consecutive").consecutive == 2);
  CHECK(ParseFlsRepetitionRule("2 consecutive").nonconsecutive == 0);
  const auto r = ParseFlsRepetitionRule("2 consecutive + 10 nonconsecutive");
  CHECK(r.consecutive == 2);
  CHECK(r.nonconsecutive == 10);
  CHECK_THROWS_AS(ParseFlsRepetitionRule("twice"), std::invalid_argument);
  CHECK_THROWS_AS(ParseFlsRepetitionRule("0 consecutive"), std::invalid_argument);
}

TEST_CASE("the consecutive rule needs two trials in a row within time and without error", "[fls]") {
  const FlsTask task = PatternCut();
  // The thesis's resident 4 (122 s, 127 s with an error) is not proficient; 94 s then 97 s without error is.
  CHECK_FALSE(EvaluateFlsHistory(task, {{122, 0}, {127, 1}}).proficient);
  const auto ok = EvaluateFlsHistory(task, {{120, 0}, {94, 0}, {97, 0}});
  CHECK(ok.proficient);
  CHECK(*ok.proficient_at_trial == 3);
  // Within time but with an error breaks the run.
  const auto broken = EvaluateFlsHistory(task, {{90, 0}, {80, 1}, {95, 0}});
  CHECK_FALSE(broken.proficient);
  CHECK(broken.best_consecutive == 1);
  CHECK(broken.remaining_consecutive == 1);
}

TEST_CASE("the non-consecutive rule counts ten further passes anywhere in the history", "[fls]") {
  const FlsTask task = PegTransfer();
  std::vector<FlsTrial> trials;
  for (int i = 0; i < 10; ++i) trials.push_back({45, 0}), trials.push_back({60, 0});  // ten isolated passes
  auto s = EvaluateFlsHistory(task, trials);
  CHECK_FALSE(s.proficient);
  CHECK(s.at_level == 10);
  CHECK_FALSE(s.consecutive_met);
  trials.push_back({40, 0});
  trials.push_back({41, 0});  // now two in a row, ten more elsewhere... but the first of the run was one of ten
  s = EvaluateFlsHistory(task, trials);
  CHECK(s.consecutive_met);
  CHECK(s.remaining_nonconsecutive == 0);
  CHECK(s.proficient);
  CHECK(*s.proficient_at_trial == 22);
  const auto short_history = EvaluateFlsHistory(task, {{40, 0}, {41, 0}, {42, 0}});
  CHECK(short_history.consecutive_met);
  CHECK(short_history.remaining_nonconsecutive == 9);
  CHECK_FALSE(short_history.proficient);
}

TEST_CASE("the normalised score is 100 at the proficiency time, 0 at the cut-off, and penalises errors", "[fls]") {
  const FlsTask peg = PegTransfer();
  CHECK(NormalisedFlsScore(peg, {48, 0}) == Approx(100));
  CHECK(NormalisedFlsScore(peg, {300, 0}) == Approx(0));
  CHECK(NormalisedFlsScore(peg, {400, 0}) == 0);
  CHECK(NormalisedFlsScore(peg, {48, 1}) == Approx(100 * (252 - 10) / 252.0));
  const FlsTask cut = PatternCut();  // no published limit: cut-off at mean + 3 SD = 301 s
  CHECK(cut.cutoff_time_s() == Approx(301));
  CHECK(NormalisedFlsScore(cut, {98, 0}) == Approx(100));
  CHECK_THROWS_AS(NormalisedFlsScore(cut, {-1, 0}), std::invalid_argument);
  CHECK_THROWS_AS(NormalisedFlsScore(cut, {50, -2}), std::invalid_argument);
}

}  // namespace
}  // namespace st::analytics
