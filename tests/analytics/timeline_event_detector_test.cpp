// Events with hysteresis: the "no flicker from one bad frame", exchanges, idle ports and the
// procedure's start and end.
#include <catch2/catch.hpp>

#include "analytics/timeline/event_detector.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;
using st::testing::Sample;

namespace {

// Frames at 30 fps of port P1 showing `code` from t0 for n frames; collects every event.
void Feed(an::EventDetector& d, double t0, int n, const std::string& code, std::vector<an::TimelineEvent>* out,
          const std::string& type = "grasper", const std::string& port = "P1") {
  for (int i = 0; i < n; ++i)
    for (auto& e : d.Push(Sample(t0 + i / 30.0, port, code, type))) out->push_back(e);
}

int Count(const std::vector<an::TimelineEvent>& ev, an::EventKind kind) {
  return static_cast<int>(std::count_if(ev.begin(), ev.end(), [&](const auto& e) { return e.kind == kind; }));
}

}  // namespace

TEST_CASE("an insertion is confirmed after consecutive frames and dated at its first frame", "[timeline][events]") {
  an::EventDetector d;
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 30, "", &ev);
  Feed(d, 1.0, 2, "red+red", &ev);
  CHECK(ev.empty());  // two frames are not enough
  Feed(d, 1.0 + 2 / 30.0, 10, "red+red", &ev);
  REQUIRE(Count(ev, an::EventKind::kInsertion) == 1);
  REQUIRE(Count(ev, an::EventKind::kProcedureStart) == 1);
  const auto ins = *std::find_if(ev.begin(), ev.end(), [](const auto& e) { return e.kind == an::EventKind::kInsertion; });
  CHECK(ins.t_us == 1000000);
  CHECK(ins.port == "P1");
  CHECK(ins.type == "grasper");
  CHECK(ins.confidence == Approx(0.9));
}

TEST_CASE("one bad frame, blank or misread, makes no event", "[timeline][events]") {
  an::EventDetector d;
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 30, "red+red", &ev);
  ev.clear();
  Feed(d, 1.0, 1, "", &ev);             // marker missed once
  Feed(d, 1.0 + 1 / 30.0, 30, "red+red", &ev);
  Feed(d, 2.1, 1, "green+blue", &ev, "needle_holder");  // misread once
  Feed(d, 2.1 + 1 / 30.0, 30, "red+red", &ev);
  CHECK(ev.empty());
}

TEST_CASE("low-confidence frames count for neither state", "[timeline][events]") {
  an::EventDetector d;
  std::vector<an::TimelineEvent> ev;
  for (int i = 0; i < 30; ++i)
    for (auto& e : d.Push(Sample(i / 30.0, "P1", "red+red", "grasper", 0.1))) ev.push_back(e);
  CHECK(ev.empty());
}

TEST_CASE("a removal then another instrument in the same port is an exchange", "[timeline][events]") {
  an::EventDetector d;
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 60, "blue+blue", &ev, "hook");
  Feed(d, 2.0, 150, "", &ev);
  Feed(d, 7.0, 30, "green+green", &ev, "clip_applier");
  REQUIRE(Count(ev, an::EventKind::kRemoval) == 1);
  REQUIRE(Count(ev, an::EventKind::kExchange) == 1);
  const auto ex = *std::find_if(ev.begin(), ev.end(), [](const auto& e) { return e.kind == an::EventKind::kExchange; });
  CHECK(ex.previous_type == "hook");
  CHECK(ex.type == "clip_applier");
  CHECK(ex.t_us == 7000000);
}

TEST_CASE("an insertion long after the removal is not an exchange", "[timeline][events]") {
  an::EventDetectorOptions o;
  o.exchange_window_s = 60;
  an::EventDetector d(o);
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 60, "blue+blue", &ev, "hook");
  Feed(d, 2.0, 30, "", &ev, "hook", "P1");
  Feed(d, 2.0, 30, "red+red", &ev, "grasper", "P2");  // keeps the procedure open
  for (auto& e : d.Advance(100 * 1000000LL)) ev.push_back(e);
  Feed(d, 100.0, 30, "green+green", &ev, "clip_applier");
  CHECK(Count(ev, an::EventKind::kExchange) == 0);
  CHECK(Count(ev, an::EventKind::kInsertion) == 3);
}

TEST_CASE("a port empty for idle_after_s is reported idle once, and not before", "[timeline][events]") {
  an::EventDetectorOptions o;
  o.idle_after_s = 120;
  an::EventDetector d(o);
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 30, "red+red", &ev, "grasper", "P2");
  Feed(d, 0.0, 30, "blue+blue", &ev, "hook");
  Feed(d, 1.0, 30, "", &ev);
  for (auto& e : d.Advance(100 * 1000000LL)) ev.push_back(e);
  CHECK(Count(ev, an::EventKind::kPortIdle) == 0);
  for (auto& e : d.Advance(122 * 1000000LL)) ev.push_back(e);
  for (auto& e : d.Advance(200 * 1000000LL)) ev.push_back(e);
  REQUIRE(Count(ev, an::EventKind::kPortIdle) == 1);
  CHECK(std::find_if(ev.begin(), ev.end(), [](const auto& e) { return e.kind == an::EventKind::kPortIdle; })->port == "P1");
}

TEST_CASE("the procedure ends at the last removal once every port stayed empty", "[timeline][events]") {
  an::EventDetectorOptions o;
  o.end_after_s = 600;
  an::EventDetector d(o);
  std::vector<an::TimelineEvent> ev;
  Feed(d, 0.0, 30, "red+red", &ev);
  Feed(d, 10.0, 30, "", &ev);
  for (auto& e : d.Advance(300 * 1000000LL)) ev.push_back(e);
  CHECK(Count(ev, an::EventKind::kProcedureEnd) == 0);  // a pause is not an end
  CHECK(d.in_procedure());
  for (auto& e : d.Advance(611 * 1000000LL)) ev.push_back(e);
  REQUIRE(Count(ev, an::EventKind::kProcedureEnd) == 1);
  CHECK(ev.back().t_us == 10000000);
  ev.clear();
  Feed(d, 2000.0, 30, "red+red", &ev);  // the next patient
  CHECK(Count(ev, an::EventKind::kProcedureStart) == 1);
  for (auto& e : d.Finish(2100 * 1000000LL)) ev.push_back(e);
  CHECK(Count(ev, an::EventKind::kProcedureEnd) == 1);
}
