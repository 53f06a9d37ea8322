// Each anomaly rule made to fire, and kept silent, as the issue asks.
#include <catch2/catch.hpp>

#include "analytics/timeline/anomaly_rules.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

namespace {

std::int64_t Us(double s) { return static_cast<std::int64_t>(s * 1e6); }

int Fired(const std::vector<an::Alert>& alerts, const std::string& rule) {
  return static_cast<int>(std::count_if(alerts.begin(), alerts.end(), [&](const auto& a) { return a.rule == rule; }));
}

// Runs phase `k` from t0 for `seconds`, one OnPhase per 10 s, collecting alerts.
void RunPhase(an::AnomalyDetector& d, int k, double t0, double seconds, std::vector<an::Alert>* out) {
  for (double t = 0; t <= seconds; t += 10)
    for (auto& a : d.OnPhase(Us(t0 + t), k, t, 0.95)) out->push_back(a);
}

an::TimelineEvent Exchange(double t_s, const std::string& type, const std::string& previous_type) {
  an::TimelineEvent e;
  e.kind = an::EventKind::kExchange;
  e.t_us = Us(t_s);
  e.port = "P2";
  e.type = type;
  e.previous_type = previous_type;
  e.instrument = type;
  return e;
}

}  // namespace

TEST_CASE("procedure started and ended fire on their events only", "[timeline][anomaly]") {
  const auto model = st::testing::ThreePhaseModel();
  an::AnomalyDetector d(model, {});
  an::TimelineEvent e;
  e.kind = an::EventKind::kInsertion;
  CHECK(d.OnEvent(e).empty());
  e.kind = an::EventKind::kProcedureStart;
  CHECK(Fired(d.OnEvent(e), "procedure_started") == 1);
  e.kind = an::EventKind::kProcedureEnd;
  CHECK(Fired(d.OnEvent(e), "procedure_ended") == 1);
}

TEST_CASE("a phase past its 90th percentile fires once; a usual one stays silent", "[timeline][anomaly]") {
  const auto model = st::testing::ThreePhaseModel();  // "dissect": median 600 s, log sd 0.3 -> p90 ~ 882 s
  an::AnomalyOptions o;
  o.overrun_percentile = 90;
  o.min_phase_dwell_s = 0;
  std::vector<an::Alert> alerts;
  an::AnomalyDetector quiet(model, o);
  RunPhase(quiet, 1, 0, 800, &alerts);
  CHECK(Fired(alerts, "phase_overrun") == 0);
  an::AnomalyDetector loud(model, o);
  RunPhase(loud, 1, 0, 1500, &alerts);
  REQUIRE(Fired(alerts, "phase_overrun") == 1);
  const auto& a = *std::find_if(alerts.begin(), alerts.end(), [](const auto& x) { return x.rule == "phase_overrun"; });
  CHECK(a.value == Approx(890).margin(10));
}

TEST_CASE("a phase after a later one is out of order; the expected order and a brief waver are not", "[timeline][anomaly]") {
  const auto model = st::testing::ThreePhaseModel();
  std::vector<an::Alert> in_order, waver, back;
  an::AnomalyDetector a(model, {});
  RunPhase(a, 0, 0, 100, &in_order);
  RunPhase(a, 1, 110, 500, &in_order);
  RunPhase(a, 2, 620, 150, &in_order);
  CHECK(Fired(in_order, "phase_out_of_order") == 0);
  an::AnomalyDetector b(model, {});  // 60 s dwell: a 20 s excursion back does not count
  RunPhase(b, 1, 0, 300, &waver);
  RunPhase(b, 0, 310, 20, &waver);
  RunPhase(b, 1, 340, 300, &waver);
  CHECK(Fired(waver, "phase_out_of_order") == 0);
  an::AnomalyDetector c(model, {});
  RunPhase(c, 2, 0, 200, &back);
  RunPhase(c, 1, 210, 300, &back);
  CHECK(Fired(back, "phase_out_of_order") == 1);
}

TEST_CASE("a clip applier replaced three times in five minutes fires; spread out or other types do not", "[timeline][anomaly]") {
  const auto model = st::testing::ThreePhaseModel();
  an::AnomalyOptions o;
  o.exchange_repeats = 3;
  o.exchange_window_s = 300;
  std::vector<an::Alert> alerts;
  an::AnomalyDetector spread(model, o);
  for (double t : {0.0, 400.0, 800.0}) for (auto& a : spread.OnEvent(Exchange(t, "clip_applier", "clip_applier"))) alerts.push_back(a);
  CHECK(Fired(alerts, "repeated_exchange") == 0);
  an::AnomalyDetector changes(model, o);  // normal work: different instruments, or a hook out for cleaning
  for (double t : {0.0, 60.0, 120.0, 180.0}) for (auto& a : changes.OnEvent(Exchange(t, "clip_applier", "hook"))) alerts.push_back(a);
  for (double t : {0.0, 60.0, 120.0, 180.0}) for (auto& a : changes.OnEvent(Exchange(t, "hook", "hook"))) alerts.push_back(a);
  CHECK(Fired(alerts, "repeated_exchange") == 0);
  an::AnomalyDetector failing(model, o);
  for (double t : {0.0, 90.0, 200.0}) for (auto& a : failing.OnEvent(Exchange(t, "clip_applier", "clip_applier"))) alerts.push_back(a);
  REQUIRE(Fired(alerts, "repeated_exchange") == 1);
  CHECK(alerts.back().value == 3);
}

TEST_CASE("about to finish fires once within the lead, not earlier and not in the first minutes", "[timeline][anomaly]") {
  const auto model = st::testing::ThreePhaseModel();
  an::AnomalyOptions o;
  o.finish_lead_s = 600;
  o.finish_min_elapsed_s = 300;
  an::AnomalyDetector d(model, o);
  CHECK(d.OnPrediction(Us(60), 100, 60).empty());      // too early to trust
  CHECK(d.OnPrediction(Us(400), 900, 400).empty());    // beyond the lead
  const auto a = d.OnPrediction(Us(700), 580, 700);
  REQUIRE(Fired(a, "about_to_finish") == 1);
  CHECK(a[0].value == 580);
  CHECK(d.OnPrediction(Us(760), 520, 760).empty());    // once
}
