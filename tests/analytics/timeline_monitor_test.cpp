// The live entry point: events in, timeline, phase, predicted end and alerts out.
#include <catch2/catch.hpp>

#include "analytics/timeline/procedure_monitor.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;

namespace {
std::int64_t Us(double s) { return static_cast<std::int64_t>(s * 1e6); }

struct Log {
  std::vector<an::TimelineEvent> events;
  std::vector<an::Alert> alerts;
  std::vector<an::Prediction> predictions;
  void Take(const an::MonitorUpdate& u) {
    events.insert(events.end(), u.events.begin(), u.events.end());
    alerts.insert(alerts.end(), u.alerts.begin(), u.alerts.end());
    if (u.prediction) predictions.push_back(*u.prediction);
  }
  int Rule(const std::string& r) const {
    return static_cast<int>(std::count_if(alerts.begin(), alerts.end(), [&](const auto& a) { return a.rule == r; }));
  }
};

// open 0-120 s (grasper), dissect 120-720 s (grasper + hook), close 720-900 s (grasper + bag).
void RunProcedure(an::ProcedureMonitor& m, Log* log) {
  log->Take(m.PushState("P1", Us(0), "red+red", "Grasper", "grasper"));
  log->Take(m.PushState("P2", Us(125), "blue+blue", "Hook", "hook"));
  for (double t = 130; t < 720; t += 30) log->Take(m.Advance(Us(t)));
  log->Take(m.PushState("P2", Us(715), "", "", ""));
  log->Take(m.PushState("P3", Us(722), "red+blue", "Bag", "specimen_bag"));
  for (double t = 730; t < 900; t += 30) log->Take(m.Advance(Us(t)));
  log->Take(m.PushState("P3", Us(898), "", "", ""));
  log->Take(m.PushState("P1", Us(900), "", "", ""));
  log->Take(m.Finish(Us(960)));
}
}  // namespace

TEST_CASE("a monitored procedure yields its events, phases, a converging predicted end and its notices", "[timeline][monitor]") {
  an::MonitorOptions o;
  o.anomalies.finish_lead_s = 300;
  an::ProcedureMonitor m(st::testing::ThreePhaseModel(), o);
  Log log;
  RunProcedure(m, &log);
  CHECK(log.events.front().kind == an::EventKind::kProcedureStart);
  CHECK(log.events.back().kind == an::EventKind::kProcedureEnd);
  CHECK(log.events.back().t_us == Us(900));
  CHECK(log.Rule("procedure_started") == 1);
  CHECK(log.Rule("procedure_ended") == 1);
  CHECK(log.Rule("about_to_finish") == 1);
  CHECK(log.Rule("phase_out_of_order") == 0);
  CHECK(log.Rule("phase_overrun") == 0);
  REQUIRE(log.predictions.size() >= 15);  // every minute and at every event
  // Phases recognised in order; the predicted end converges on 900 s.
  std::vector<std::string> seen;
  for (const auto& p : log.predictions)
    if (!p.phase_name.empty() && (seen.empty() || seen.back() != p.phase_name)) seen.push_back(p.phase_name);
  CHECK(log.predictions.front().phase_name.empty());  // at the first insertion no step has been observed
  CHECK(seen == std::vector<std::string>{"open", "dissect", "close"});
  const auto& late = *std::find_if(log.predictions.begin(), log.predictions.end(), [](const auto& p) { return p.t_us >= Us(780); });
  CHECK(std::abs(late.predicted_end_us - Us(900)) < Us(90));
  CHECK(late.end_low_us <= late.predicted_end_us);
  CHECK(late.predicted_end_us <= late.end_high_us);
  CHECK(!m.in_procedure());
}

TEST_CASE("minute updates come even when nothing happens", "[timeline][monitor]") {
  an::ProcedureMonitor m(st::testing::ThreePhaseModel());
  Log log;
  log.Take(m.PushState("P1", Us(0), "red+red", "Grasper", "grasper"));
  log.predictions.clear();
  for (double t = 10; t <= 300; t += 10) log.Take(m.Advance(Us(t)));
  CHECK(log.predictions.size() == 5);
  CHECK(log.predictions.back().t_us == Us(300));
}

TEST_CASE("monitor options are checked", "[timeline][monitor]") {
  an::MonitorOptions o;
  o.prediction_interval_s = 0;
  CHECK_THROWS_WITH(an::ProcedureMonitor(st::testing::ThreePhaseModel(), o), Catch::Contains("prediction_interval_s"));
}
