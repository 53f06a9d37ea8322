// Grasps in a session's summary (session_metrics.h): counted and timed on every instrument that reports
// its jaw opening, reported but kept out of skill cohorts (metric_catalog.h).
#include <catch2/catch.hpp>

#include <cmath>

#include "analytics/metrics/metric_catalog.h"
#include "analytics/metrics/session_metrics.h"

TEST_CASE("a session's summary counts and times the grasps of every instrument with a jaw signal", "[grasp][metrics]") {
  // Two ports at 30 Hz for 10 s: one closes its jaws twice for a second each, the other has no jaw signal.
  std::vector<st::analytics::InstrumentSample> samples;
  for (int k = 0; k < 300; ++k) {
    const double t_s = k / 30.0;
    for (const char* port : {"P1", "P2"}) {
      st::analytics::InstrumentSample s;
      s.t_us = static_cast<std::int64_t>(t_s * 1e6);
      s.port = port;
      s.code = "red+red";
      s.tip_in_room_mm = Eigen::Vector3d(10 * std::sin(t_s), 5 * t_s, 1000);
      const bool closed = (t_s >= 2 && t_s < 3) || (t_s >= 6 && t_s < 7);
      if (s.port == "P1") s.gripper_rad = closed ? 0.05 : 0.6;
      samples.push_back(s);
    }
  }
  const auto metrics = st::analytics::ComputeSessionMetrics(samples);
  REQUIRE(metrics.find("grasps"));
  CHECK(*metrics.find("grasps") == 2);
  CHECK(*metrics.find("grasp_time_s") == Approx(2.0).margin(0.1));  // two closings of one second, to a frame or so
  CHECK_FALSE(st::analytics::FindMetric("grasps")->cohort_feature);
}

TEST_CASE("a session without any jaw signal has no grasp figures", "[grasp][metrics]") {
  std::vector<st::analytics::InstrumentSample> samples;
  for (int k = 0; k < 90; ++k) {
    st::analytics::InstrumentSample s;
    s.t_us = static_cast<std::int64_t>(k * 1e6 / 30);
    s.port = "P1";
    s.code = "red+red";
    s.tip_in_room_mm = Eigen::Vector3d(k, 0, 1000);
    samples.push_back(s);
  }
  CHECK_FALSE(st::analytics::ComputeSessionMetrics(samples).find("grasps"));
}
