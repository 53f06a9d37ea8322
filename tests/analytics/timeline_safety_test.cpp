// Safety rules on live tips: each fires when broken and stays silent otherwise.
#include <catch2/catch.hpp>

#include "analytics/timeline/safety_rules.h"
#include "timeline_fixtures.h"

namespace an = st::analytics;
using st::testing::TipSample;

namespace {

int Fired(const std::vector<an::Alert>& alerts, const std::string& rule) {
  return static_cast<int>(std::count_if(alerts.begin(), alerts.end(), [&](const auto& a) { return a.rule == rule; }));
}

// A tip moving from a to b at 30 fps over `seconds`.
std::vector<an::Alert> Move(an::SafetyMonitor& m, double t0, double seconds, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const std::string& type = "hook") {
  std::vector<an::Alert> out;
  const int n = static_cast<int>(seconds * 30);
  for (int i = 0; i <= n; ++i)
    for (auto& x : m.Push(TipSample(t0 + i / 30.0, "P2", type, a + (b - a) * (static_cast<double>(i) / n)))) out.push_back(x);
  return out;
}

an::SafetyRules Zones() {
  an::SafetyRules r;
  an::NoFlyZone box{"common bile duct", an::NoFlyZone::Kind::kBox, {0, 0, 0}, {20, 20, 20}, 0};
  an::NoFlyZone sphere{"artery", an::NoFlyZone::Kind::kSphere, {100, 0, 0}, {0, 0, 0}, 10};
  an::NoFlyZone half{"below the liver bed", an::NoFlyZone::Kind::kHalfSpace, {0, 0, 200}, {0, 0, 1}, 0};
  r.zones = {box, sphere, half};
  return r;
}

}  // namespace

TEST_CASE("a tip entering a box, sphere or half-space zone fires once with its depth", "[timeline][safety]") {
  an::SafetyMonitor m(Zones());
  auto a = Move(m, 0, 2, {10, 10, -50}, {10, 10, 10});  // into the box, 10 mm deep at the end
  REQUIRE(Fired(a, "no_fly_zone") == 1);
  CHECK(a[0].port == "P2");
  CHECK(a[0].value > 0);
  CHECK(a[0].detail.find("common bile duct") != std::string::npos);
  CHECK(Fired(Move(m, 2, 1, {10, 10, 10}, {10, 10, 12}), "no_fly_zone") == 0);  // still inside: no repeat
  CHECK(Fired(Move(m, 3, 3, {100, 40, 0}, {100, 5, 0}), "no_fly_zone") == 1);   // sphere
  CHECK(Fired(Move(m, 6, 3, {300, 300, 150}, {300, 300, 210}), "no_fly_zone") == 1);  // half-space
}

TEST_CASE("a tip that passes beside every zone raises nothing", "[timeline][safety]") {
  an::SafetyMonitor m(Zones());
  CHECK(Move(m, 0, 3, {-50, -50, 100}, {60, -50, 100}).empty());
  CHECK(Move(m, 3, 3, {60, -50, 100}, {100, -30, 100}).empty());
}

TEST_CASE("a grasper still past the limit fires; a moving grasper or a still hook does not", "[timeline][safety]") {
  an::SafetyRules r;
  r.idle_limit_s = 60;
  r.idle_radius_mm = 3;
  an::SafetyMonitor still(r);
  std::vector<an::Alert> a;
  for (int i = 0; i < 30 * 70; ++i)  // 70 s within +-1 mm
    for (auto& x : still.Push(TipSample(i / 30.0, "P1", "grasper", {std::sin(i * 0.1), 0, 100}))) a.push_back(x);
  REQUIRE(Fired(a, "idle_instrument") == 1);
  CHECK(a[0].value == Approx(60).margin(0.1));
  an::SafetyMonitor moving(r);
  a.clear();
  for (int i = 0; i < 30 * 70; ++i)  // a slow 10 mm sweep every 20 s
    for (auto& x : moving.Push(TipSample(i / 30.0, "P1", "grasper", {10 * std::sin(i / 30.0 * 0.3), 0, 100}))) a.push_back(x);
  CHECK(Fired(a, "idle_instrument") == 0);
  an::SafetyMonitor hook(r);
  a.clear();
  for (int i = 0; i < 30 * 70; ++i)
    for (auto& x : hook.Push(TipSample(i / 30.0, "P1", "hook", {0, 0, 100}))) a.push_back(x);
  CHECK(Fired(a, "idle_instrument") == 0);
}

TEST_CASE("a tip faster than the limit fires; normal motion with tracking jitter does not", "[timeline][safety]") {
  an::SafetyRules r;
  r.max_tip_speed_mm_s = 200;
  an::SafetyMonitor fast(r);
  const auto a = Move(fast, 0, 0.5, {0, 0, 100}, {200, 0, 100});  // 400 mm/s
  REQUIRE(Fired(a, "tip_speed") == 1);
  CHECK(a[0].value == Approx(400).epsilon(0.1));
  an::SafetyMonitor normal(r);
  std::vector<an::Alert> b;
  for (int i = 0; i < 300; ++i) {  // 50 mm/s with +-1 mm frame jitter (jitter alone differentiates to 60 mm/s/frame)
    const double jitter = (i % 2 ? 1.0 : -1.0);
    for (auto& x : normal.Push(TipSample(i / 30.0, "P2", "hook", {50.0 * i / 30.0, jitter, 100}))) b.push_back(x);
  }
  CHECK(Fired(b, "tip_speed") == 0);
}

TEST_CASE("bad zone definitions are refused with their name", "[timeline][safety]") {
  an::SafetyRules r;
  r.zones = {{"flat box", an::NoFlyZone::Kind::kBox, {0, 0, 0}, {10, 0, 10}, 0}};
  CHECK_THROWS_WITH(an::SafetyMonitor(r), Catch::Contains("flat box"));
}
