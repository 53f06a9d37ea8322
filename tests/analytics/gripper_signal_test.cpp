// The forceps tracker's jaw opening as a track's gripper signal: a one-frame misreading is removed by the
// running median; interpolated between readings around each sample, unknown across lost frames longer than
// the gap, before the first and after the last reading.
#include <catch2/catch.hpp>

#include <cmath>

#include "analytics/metrics/grasp.h"
#include "analytics/trajectory/gripper_signal.h"

using namespace st::analytics;

namespace {

InstrumentTrack TrackAt(const std::vector<std::int64_t>& t_us) {
  InstrumentTrack track;
  track.port = "P1";
  for (auto t : t_us) track.push(t, Eigen::Vector3d(0, 0, 0));
  return track;
}

}  // namespace

TEST_CASE("the gripper signal is interpolated onto a track's samples", "[analytics][gripper]") {
  const double nan = InstrumentSample::kUnknown;
  GripperSignal signal;
  // 30 Hz readings, one lost frame (kept: a one-frame loss is inside the 0.1 s gap), then three lost.
  signal.t_us = {0, 33333, 66667, 100000, 133333, 166667, 200000, 233333, 266667};
  signal.opening_rad = {0.0, 0.3, nan, 0.9, nan, nan, nan, 0.2, 0.4};
  InstrumentTrack track = TrackAt({-10000, 0, 16667, 50000, 150000, 250000, 266667, 300000});
  GripperAttachOptions unfiltered;
  unfiltered.median_readings = 1;
  const std::size_t known = AttachGripper(track, signal, unfiltered);
  REQUIRE(track.gripper_rad.size() == track.size());
  CHECK(std::isnan(track.gripper_rad[0]));                        // before the first reading
  CHECK(track.gripper_rad[1] == Approx(0.0));                     // on a reading
  CHECK(track.gripper_rad[2] == Approx(0.15).margin(1e-3));       // half-way between 0 and 0.3
  CHECK(track.gripper_rad[3] == Approx(0.3 + 0.6 * 16667.0 / 66667.0).margin(1e-3));  // across the lost frame
  CHECK(std::isnan(track.gripper_rad[4]));                        // inside the 133 ms loss
  CHECK(track.gripper_rad[5] == Approx(0.3).margin(1e-3));
  CHECK(track.gripper_rad[6] == Approx(0.4));
  CHECK(std::isnan(track.gripper_rad[7]));                        // after the last reading
  CHECK(known == 5);
}

TEST_CASE("one misread frame of the gripper signal is not a grasp", "[analytics][gripper]") {
  // Closed jaws read open for one frame at 10, open jaws read closed for two frames at 30-31 (30 Hz).
  GripperSignal signal;
  std::vector<std::int64_t> t_us;
  for (int f = 0; f < 60; ++f) {
    t_us.push_back(static_cast<std::int64_t>(std::llround(f * 1e6 / 30.0)));
    signal.t_us.push_back(t_us.back());
    const double truth = f < 20 ? 0.0 : 0.6;
    signal.opening_rad.push_back(f == 10 ? 0.8 : (f == 30 || f == 31) ? 0.0 : truth);
  }
  InstrumentTrack track = TrackAt(t_us);
  AttachGripper(track, signal);
  CHECK(ComputeGrasps(track.t_us, track.gripper_rad).grasps == 0);
  for (int f = 0; f < 60; ++f) CHECK(track.gripper_rad[static_cast<size_t>(f)] == Approx(f < 20 ? 0.0 : 0.6));
  GripperAttachOptions unfiltered;
  unfiltered.median_readings = 1;
  AttachGripper(track, signal, unfiltered);
  CHECK(ComputeGrasps(track.t_us, track.gripper_rad).grasps == 1);  // the frame-10 spike opens jaws that then "close"
}

TEST_CASE("a broken gripper signal is refused by name", "[analytics][gripper]") {
  InstrumentTrack track = TrackAt({0, 1000});
  GripperSignal backwards{{0, 50000, 40000}, {0.1, 0.2, 0.3}};
  CHECK_THROWS_WITH(AttachGripper(track, backwards), Catch::Contains("times must increase"));
  GripperSignal ragged{{0, 50000}, {0.1}};
  CHECK_THROWS_WITH(AttachGripper(track, ragged), Catch::Contains("differ in length"));
  GripperAttachOptions bad;
  bad.max_gap_s = 0;
  CHECK_THROWS_WITH(AttachGripper(track, GripperSignal{}, bad), Catch::Contains("max_gap_s"));
  GripperAttachOptions even;
  even.median_readings = 4;
  CHECK_THROWS_WITH(AttachGripper(track, GripperSignal{}, even), Catch::Contains("median_readings"));
}
