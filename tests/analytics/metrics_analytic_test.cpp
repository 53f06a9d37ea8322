// Dexterity metrics on analytic trajectories whose true values are known in closed form (issue 7, "Must
// show"): circle path and curvature, jerk of a constant-speed line, tremor share of an added 10 Hz
// oscillation, invariance to the input sampling rate.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "analytics/metrics/attention.h"
#include "analytics/metrics/bimanual.h"
#include "analytics/metrics/instrument_metrics.h"
#include "analytics/metrics/session_metrics.h"
#include "analytics/trajectory/butterworth.h"
#include "analytics/trajectory/trajectory.h"

namespace st::analytics {
namespace {

constexpr double kPi = std::numbers::pi;
using PathFn = std::function<Eigen::Vector3d(double)>;

// A track of p(t) sampled at rate_hz over [0, duration_s], optionally with timing jitter (uniform, +-jitter_s).
InstrumentTrack Sample(const PathFn& p, double rate_hz, double duration_s, double jitter_s = 0, unsigned seed = 1) {
  InstrumentTrack track;
  track.port = "P1";
  track.code = "red+blue";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-jitter_s, jitter_s);
  const auto n = static_cast<long>(std::llround(duration_s * rate_hz));
  for (long k = 0; k <= n; ++k) {
    double t = static_cast<double>(k) / rate_hz;
    if (k > 0 && k < n) t += jitter(rng);
    const auto t_us = std::llround(t * 1e6);
    track.push(t_us, p(static_cast<double>(t_us) * 1e-6));
  }
  return track;
}

InstrumentMetrics Metrics(const InstrumentTrack& track, const TrajectoryOptions& t = {}, const MetricsOptions& m = {}) {
  return ComputeInstrumentMetrics(BuildTrajectory(track, t), m);
}

PathFn Circle(double r_mm, double period_s) {
  return [=](double t) {
    const double w = 2 * kPi / period_s;
    return Eigen::Vector3d(r_mm * std::cos(w * t), r_mm * std::sin(w * t), 100.0);
  };
}

TEST_CASE("a circle of radius r gives path 2 pi r within 0.1 % and curvature radius r within 1 %", "[metrics]") {
  for (const double r : {15.0, 40.0, 120.0}) {
    const auto m = Metrics(Sample(Circle(r, 8.0), 30.0, 8.0));
    CHECK(m.path_length_mm == Approx(2 * kPi * r).epsilon(0.001));
    CHECK(m.mean_curvature_radius_mm == Approx(r).epsilon(0.01));
    CHECK(m.mean_distance_to_centre_mm == Approx(r).epsilon(0.01));
    CHECK(m.bbox_area_mm2 == Approx(4 * r * r).epsilon(0.01));
    CHECK(m.hull_area_mm2 == Approx(kPi * r * r).epsilon(0.01));
    CHECK(m.mean_speed_mm_s == Approx(2 * kPi * r / 8.0).epsilon(0.001));
    CHECK(m.completion_time_s == Approx(8.0));
  }
}

TEST_CASE("a constant-speed line gives near-zero jerk and maximal smoothness", "[metrics]") {
  const auto line = [](double t) { return Eigen::Vector3d(10 + 25 * t, -5 + 10 * t, 3 * t); };
  const auto m = Metrics(Sample(line, 30.0, 12.0));
  const double speed = std::sqrt(25.0 * 25 + 10 * 10 + 3 * 3);
  // A millionth of a typical hand's rms jerk (~1e3 mm/s^3): rounding only.
  CHECK(m.jerk_rms_mm_s3 < 1e-3);
  // Real movements score LDLJ between about -5 and -30; jerk-free motion reaches the cap -ln(1e-20) = 46
  // up to rounding.
  CHECK(m.log_dimensionless_jerk > 30);
  CHECK(m.mean_speed_mm_s == Approx(speed).epsilon(1e-4));
  CHECK(m.peak_speed_mm_s == Approx(speed).epsilon(1e-4));
  CHECK(m.mean_acceleration_mm_s2 < 1e-6);
  CHECK(m.mean_curvature_radius_mm == Approx(MetricsOptions{}.curvature_radius_cap_mm));
  CHECK(m.economy_of_motion == Approx(1.0).epsilon(1e-4));
  CHECK(m.idle_time_s == 0.0);
}

TEST_CASE("an added 10 Hz tremor of known amplitude gives the expected high-frequency share", "[metrics]") {
  // Slow circle of radius R (x, y) plus a tremor of amplitude A on z: per axis, a sinusoid of amplitude c
  // carries energy c^2/2, so the tremor share is (A^2/2) / (R^2/2 + R^2/2 + A^2/2).
  const double r = 20, period = 10;
  for (const double a : {0.5, 2.0, 5.0}) {
    const auto path = [&](double t) {
      Eigen::Vector3d p = Circle(r, period)(t);
      p.z() += a * std::sin(2 * kPi * 10.0 * t);
      return p;
    };
    const auto m = Metrics(Sample(path, 30.0, 60.0));
    const double expected = (a * a / 2) / (r * r + a * a / 2);
    CHECK(m.hf_energy_share == Approx(expected).epsilon(0.05));
  }
  const auto still_hand = Metrics(Sample(Circle(r, period), 30.0, 60.0));
  CHECK(still_hand.hf_energy_share < 1e-4);
}

TEST_CASE("changing the input sampling rate leaves the metrics unchanged within stated tolerances", "[metrics]") {
  // A smooth 3-D hand path (0.15 - 1.2 Hz content, 20-40 mm excursions), recorded at 25-120 Hz with
  // +-2 ms timing jitter, resampled to 30 Hz. Tolerances: 1 % on geometric totals (path, areas, distances),
  // 2 % on speeds and curvature, 5 % on acceleration and jerk (differentiation amplifies the interpolation
  // error of the slowest input), 0.3 on LDLJ and 0.05 on SPARC (typical expert-novice gaps are ~2 and ~0.5),
  // 0.005 on the tremor share.
  const auto path = [](double t) {
    return Eigen::Vector3d(40 * std::sin(2 * kPi * 0.15 * t) + 8 * std::sin(2 * kPi * 1.2 * t + 0.3),
                           30 * std::cos(2 * kPi * 0.23 * t) + 5 * std::sin(2 * kPi * 0.9 * t),
                           20 * std::sin(2 * kPi * 0.31 * t + 1.0));
  };
  const auto ref = Metrics(Sample(path, 30.0, 40.0));
  for (const double rate : {25.0, 60.0, 120.0}) {
    INFO("input rate " << rate << " Hz");
    const auto m = Metrics(Sample(path, rate, 40.0, 0.002, static_cast<unsigned>(rate)));
    CHECK(m.completion_time_s == Approx(ref.completion_time_s).epsilon(1e-6));
    CHECK(m.path_length_mm == Approx(ref.path_length_mm).epsilon(0.01));
    CHECK(m.bbox_area_mm2 == Approx(ref.bbox_area_mm2).epsilon(0.01));
    CHECK(m.hull_area_mm2 == Approx(ref.hull_area_mm2).epsilon(0.01));
    CHECK(m.bbox_volume_mm3 == Approx(ref.bbox_volume_mm3).epsilon(0.01));
    CHECK(m.mean_distance_to_centre_mm == Approx(ref.mean_distance_to_centre_mm).epsilon(0.01));
    CHECK(m.mean_speed_mm_s == Approx(ref.mean_speed_mm_s).epsilon(0.02));
    CHECK(m.peak_speed_mm_s == Approx(ref.peak_speed_mm_s).epsilon(0.02));
    CHECK(m.mean_curvature_radius_mm == Approx(ref.mean_curvature_radius_mm).epsilon(0.02));
    CHECK(m.mean_acceleration_mm_s2 == Approx(ref.mean_acceleration_mm_s2).epsilon(0.05));
    CHECK(m.jerk_rms_mm_s3 == Approx(ref.jerk_rms_mm_s3).epsilon(0.05));
    CHECK(m.log_dimensionless_jerk == Approx(ref.log_dimensionless_jerk).margin(0.3));
    CHECK(m.sparc == Approx(ref.sparc).margin(0.05));
    CHECK(m.economy_of_motion == Approx(ref.economy_of_motion).margin(0.01));
    CHECK(m.hf_energy_share == Approx(ref.hf_energy_share).margin(0.005));
  }
}

TEST_CASE("gaps longer than max_gap_s split the trajectory and add no travel", "[metrics][trajectory]") {
  InstrumentTrack track;
  track.port = "P2";
  const auto frame_us = [](int k) { return std::llround(k * 1e6 / 30); };
  for (int k = 0; k <= 60; ++k) track.push(frame_us(k), {static_cast<double>(k), 0, 0});             // 0-2 s, 1 mm/frame
  for (int k = 0; k <= 60; ++k) track.push(5'000'000 + frame_us(k), {500.0 + k, 0, 0});           // 5-7 s
  const Trajectory tr = BuildTrajectory(track);
  REQUIRE(tr.segments.size() == 2);
  const auto m = ComputeInstrumentMetrics(tr);
  CHECK(m.path_length_mm == Approx(120.0).epsilon(0.01));
  CHECK(m.completion_time_s == Approx(7.0).epsilon(0.001));
  CHECK(m.present_time_s == Approx(4.0).epsilon(0.02));
}

TEST_CASE("the zero-phase Butterworth keeps lines, delays nothing and attenuates 10 Hz as designed", "[trajectory]") {
  const int n = 600;
  Eigen::VectorXd line(n), tremor(n);
  for (int k = 0; k < n; ++k) line[k] = 3.0 + 0.7 * k, tremor[k] = std::sin(2 * kPi * 10.0 * k / 30.0);
  CHECK((ZeroPhaseLowPass(line, 6.0, 30.0) - line).cwiseAbs().maxCoeff() < 1e-9);
  // Forward-backward gain is |H|^2; for the bilinear Butterworth |H|^2 = 1 / (1 + (tan(pi f/fs)/tan(pi fc/fs))^4).
  const double ratio = std::tan(kPi * 10 / 30) / std::tan(kPi * 6 / 30);
  const double gain = 1 / (1 + std::pow(ratio, 4));
  const Eigen::VectorXd y = ZeroPhaseLowPass(tremor, 6.0, 30.0);
  const Eigen::VectorXd mid = y.segment(100, 400), in = tremor.segment(100, 400);
  CHECK(mid.cwiseAbs().maxCoeff() == Approx(gain * in.cwiseAbs().maxCoeff()).epsilon(0.01));
  CHECK((mid - gain * in).cwiseAbs().maxCoeff() < 0.01 * gain);  // no phase shift
  CHECK_THROWS_AS(ZeroPhaseLowPass(line, 16.0, 30.0), std::invalid_argument);
}

TEST_CASE("five separated point-to-point movements give five sub-movements and the pauses as idle time", "[metrics]") {
  // Minimum-jerk moves of 60 mm in 1 s, each followed by a 1.5 s pause.
  const auto path = [](double t) {
    const double cycle = 2.5;
    const int i = std::min(4, static_cast<int>(t / cycle));
    const double u = std::clamp((t - i * cycle) / 1.0, 0.0, 1.0);
    const double s = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    return Eigen::Vector3d(60.0 * (i + s), 0, 0);
  };
  const auto m = Metrics(Sample(path, 30.0, 12.5));
  CHECK(m.submovements == 5);
  CHECK(m.path_length_mm == Approx(300.0).epsilon(0.005));
  // Pauses of 1.5 s plus the slow ends of each move (speed < 5 mm/s for ~0.1 s at each end).
  CHECK(m.idle_time_s == Approx(5 * 1.5 + 5 * 0.2).margin(1.0));
}

TEST_CASE("the instrument axis recovered from the pivot gives the angular path", "[metrics][trajectory]") {
  // A shaft pivoting about (0, 0, 0) in a cone of half-angle 20 deg, one turn in 10 s, insertion
  // 150 + 20 sin(3 phi) mm: the axis sweeps a circle of angular radius 20 deg, so the angular path is
  // 2 pi sin(20 deg) rad, and the depth travels 3 cycles of 4 x 20 mm.
  std::vector<InstrumentSample> samples;
  const double cone = 20 * kPi / 180;
  for (int k = 0; k <= 300; ++k) {
    const double phi = 2 * kPi * k / 300.0;
    const Eigen::Vector3d u(std::sin(cone) * std::cos(phi), std::sin(cone) * std::sin(phi), std::cos(cone));
    InstrumentSample s;
    s.t_us = std::llround(k / 30.0 * 1e6);
    s.port = "P1";
    s.code = "red+green";
    s.insertion_mm = 150 + 20 * std::sin(3 * phi);
    s.tip_in_room_mm = -s.insertion_mm * u;
    samples.push_back(s);
  }
  const auto tracks = TracksFromSamples(samples);
  REQUIRE(tracks.size() == 1);
  Eigen::Vector3d pivot;
  REQUIRE(EstimatePivot(tracks[0], pivot));
  CHECK(pivot.norm() < 1e-6);
  const auto m = Metrics(tracks[0]);
  CHECK(m.angular_path_rad == Approx(2 * kPi * std::sin(cone)).epsilon(0.001));
  CHECK(m.depth_path_mm == Approx(240.0).epsilon(0.005));
}

TEST_CASE("a pivot swept at constant depth is found on the ceiling side of the tips", "[trajectory]") {
  InstrumentTrack track;
  const double cone = 15 * kPi / 180;
  const Eigen::Vector3d pivot_in_room(100, -50, 900);
  for (int k = 0; k < 100; ++k) {
    const double phi = 2 * kPi * k / 100.0;
    const Eigen::Vector3d u(std::sin(cone) * std::cos(phi), std::sin(cone) * std::sin(phi), -std::cos(cone));
    track.push(k * 33'333, pivot_in_room - 200 * u, 200);  // u points from the tip up to the handle (-z)
  }
  Eigen::Vector3d pivot;
  REQUIRE(EstimatePivot(track, pivot));
  CHECK((pivot - pivot_in_room).norm() < 1e-6);
}

TEST_CASE("mirrored hands give unit speed correlation, even shares and the known distance", "[metrics]") {
  const auto left = [](double t) { return Eigen::Vector3d(-30 - 10 * std::sin(t), 5 * std::cos(0.7 * t), 0); };
  const auto right = [](double t) { return Eigen::Vector3d(30 + 10 * std::sin(t), 5 * std::cos(0.7 * t), 0); };
  const auto a = BuildTrajectory(Sample(left, 30, 20)), b = BuildTrajectory(Sample(right, 30, 20));
  const auto m = ComputeBimanual(a, b);
  REQUIRE(m);
  CHECK(m->speed_correlation == Approx(1.0).margin(1e-6));
  CHECK(m->dominant_hand_share == Approx(0.5).margin(1e-9));
  double expected = 0;  // mean of 60 + 20 sin t over the samples
  for (int k = 0; k <= 600; ++k) expected += 60 + 20 * std::sin(k / 30.0);
  CHECK(m->mean_inter_tip_distance_mm == Approx(expected / 601).epsilon(1e-3));
}

TEST_CASE("attention/meditation similarity is 0 for equal signals and 4A/pi for opposite sines", "[metrics]") {
  EegSignals eeg;
  for (int k = 0; k <= 1000; ++k) {
    eeg.t_us.push_back(k * 100'000);
    eeg.attention.push_back(50 + 10 * std::sin(2 * kPi * k / 100.0));
    eeg.meditation.push_back(50 + 10 * std::sin(2 * kPi * k / 100.0));
  }
  CHECK(AttentionMeditationSimilarity(eeg) == Approx(0).margin(1e-9));
  for (int k = 0; k <= 1000; ++k) eeg.meditation[static_cast<std::size_t>(k)] = 50 - 10 * std::sin(2 * kPi * k / 100.0);
  CHECK(AttentionMeditationSimilarity(eeg) == Approx(2 * 10 * 2 / kPi).epsilon(0.002));
  eeg.t_us[5] = eeg.t_us[4];
  CHECK_THROWS_WITH(AttentionMeditationSimilarity(eeg), Catch::Contains("sample 5"));
}

TEST_CASE("session metrics from samples reject time going backwards, naming the sample", "[metrics]") {
  std::vector<InstrumentSample> samples(3);
  for (int i = 0; i < 3; ++i) samples[static_cast<std::size_t>(i)].port = "P1", samples[static_cast<std::size_t>(i)].code = "red+red";
  samples[0].t_us = 0, samples[1].t_us = 100, samples[2].t_us = 50;
  for (auto& s : samples) s.tip_in_room_mm = Eigen::Vector3d::Zero();
  CHECK_THROWS_WITH(ComputeSessionMetrics(samples), Catch::Contains("sample 2") && Catch::Contains("backwards"));
}

TEST_CASE("session summary sums extensive and weights intensive metrics", "[metrics]") {
  std::vector<InstrumentSample> samples;
  for (int k = 0; k <= 300; ++k) {
    for (int port = 0; port < 2; ++port) {
      InstrumentSample s;
      s.t_us = std::llround(k / 30.0 * 1e6);
      s.port = port == 0 ? "P1" : "P2";
      s.code = port == 0 ? "red+red" : "blue+blue";
      const double r = port == 0 ? 20 : 40;
      s.tip_in_room_mm = Circle(r, 10.0)(k / 30.0) + Eigen::Vector3d(port * 200.0, 0, 0);
      samples.push_back(s);
    }
  }
  const auto m = ComputeSessionMetrics(samples);
  REQUIRE(m.instruments.size() == 2);
  CHECK(*m.find("path_length_mm") == Approx(2 * kPi * 60).epsilon(0.002));
  CHECK(*m.find("mean_curvature_radius_mm") == Approx(30).epsilon(0.01));
  CHECK(*m.find("completion_time_s") == Approx(10.0));
  CHECK(*m.find("dominant_hand_share") == Approx(40.0 / 60).epsilon(0.002));
  CHECK_FALSE(m.find("attention_meditation_similarity"));
}

}  // namespace
}  // namespace st::analytics
