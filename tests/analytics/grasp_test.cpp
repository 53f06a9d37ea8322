// Grasp counts and grasp time from the jaw opening, with hysteresis against tracking noise.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "analytics/metrics/grasp.h"
#include "analytics/metrics/metric_catalog.h"

using namespace st::analytics;

namespace {

// 30 Hz jaw signal: open at 0.8 rad, closing for hold_s seconds at 0.05 rad, n times, with noise.
void Signal(int n, double hold_s, double noise_rad, std::vector<std::int64_t>& t, std::vector<double>& g) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, noise_rad);
  double time = 0;
  auto push = [&](double seconds, double level) {
    for (int k = 0; k < static_cast<int>(seconds * 30); ++k, time += 1.0 / 30) {
      t.push_back(static_cast<std::int64_t>(time * 1e6));
      g.push_back(level + noise(rng));
    }
  };
  push(1.0, 0.05);  // enters closed: not a grasp
  for (int i = 0; i < n; ++i) {
    push(1.0, 0.8);
    push(hold_s, 0.05);
  }
  push(1.0, 0.8);
}

}  // namespace

TEST_CASE("grasps are counted and timed from the jaw opening despite tracking noise", "[analytics][metrics][grasp]") {
  std::vector<std::int64_t> t;
  std::vector<double> g;
  // Noise of 3 degrees (sigma), about the forceps tracker's error, must not split or add grasps.
  Signal(4, 2.0, 0.05, t, g);
  const GraspMetrics m = ComputeGrasps(t, g);
  CHECK(m.grasps == 4);
  CHECK(m.grasp_time_s == Approx(8.0).margin(0.3));
  CHECK(m.mean_grasp_s == Approx(2.0).margin(0.1));
}

TEST_CASE("a jaw signal around a single threshold does not count as many grasps", "[analytics][metrics][grasp]") {
  std::vector<std::int64_t> t;
  std::vector<double> g;
  for (int k = 0; k < 300; ++k) t.push_back(k * 33333), g.push_back(0.26 + 0.05 * std::sin(k));  // inside the band
  CHECK(ComputeGrasps(t, g).grasps == 0);
}

TEST_CASE("grasp gaps, short blips and broken input", "[analytics][metrics][grasp]") {
  std::vector<std::int64_t> t = {0, 33333, 66666, 100000, 133333, 2000000, 2033333};
  std::vector<double> g = {0.8, 0.05, 0.8, 0.8, 0.05, 0.05, 0.8};
  // The blip at 33 ms is shorter than min_grasp_s; the closing at 133 ms is cut by the gap before 2 s, and
  // what follows the gap starts unknown.
  const GraspMetrics m = ComputeGrasps(t, g);
  CHECK(m.grasps == 0);
  GraspOptions keep_all;
  keep_all.min_grasp_s = 0;
  CHECK(ComputeGrasps(t, g, keep_all).grasps == 2);
  std::vector<double> nan(t.size(), InstrumentSample::kUnknown);
  CHECK(ComputeGrasps(t, nan).grasps == 0);
  // Lost frames (unknown readings) inside a closing keep it: open, three lost frames, closed for 0.5 s.
  std::vector<std::int64_t> t_lost;
  std::vector<double> g_lost;
  for (int f = 0; f < 40; ++f) {
    t_lost.push_back(static_cast<std::int64_t>(f) * 33333);
    g_lost.push_back(f < 10 ? 0.8 : f < 13 ? InstrumentSample::kUnknown : f < 28 ? 0.05 : 0.8);
  }
  const GraspMetrics lost = ComputeGrasps(t_lost, g_lost);
  REQUIRE(lost.grasps == 1);
  CHECK(lost.grasp_time_s == Approx(15 * 0.033333).margin(1e-3));
  CHECK_THROWS_AS(ComputeGrasps({0, 1}, {0.1}), std::invalid_argument);
  CHECK_THROWS_AS(ComputeGrasps({5, 1}, {0.1, 0.1}), std::invalid_argument);
  GraspOptions bad;
  bad.open_above_rad = 0.1;
  CHECK_THROWS_AS(ComputeGrasps(t, g, bad), std::invalid_argument);
}

TEST_CASE("grasps from one port's samples", "[analytics][metrics][grasp]") {
  std::vector<InstrumentSample> samples;
  std::vector<std::int64_t> t;
  std::vector<double> g;
  Signal(3, 1.0, 0.0, t, g);
  for (size_t k = 0; k < t.size(); ++k) {
    InstrumentSample s;
    s.t_us = t[k], s.port = "P1", s.code = "red+blue", s.gripper_rad = g[k];
    samples.push_back(s);
    s.port = "P2", s.gripper_rad = 0.8;
    samples.push_back(s);
  }
  CHECK(ComputeGrasps(samples, "P1").grasps == 3);
  CHECK(ComputeGrasps(samples, "P2").grasps == 0);
  CHECK(FindMetric("grasps") != nullptr);
  CHECK(FindMetric("grasp_time_s") != nullptr);
}
