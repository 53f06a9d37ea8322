// `smart-trocar track --forceps` and `analyze --gripper` end to end: five seconds of a rendered grasper whose
// jaws open and close once (0.45 (1 - cos(2 pi t / 3 s)) rad), tracked from a folder of frames into the
// forceps CSV; its opening is then the gripper signal of the trial's one port, which must show the one grasp
// the true opening makes, timed within a few frames. Bad gripper input is refused by name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "analytics/metrics/grasp.h"
#include "server/io/forceps_csv.h"
#include "server/io/tool_csv.h"
#include "tests/server/run_cli.h"
#include "vision/forceps/forceps_scenes.h"

namespace fs = std::filesystem;
using namespace st;

namespace {

constexpr int kFrames = 150;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[v.size() / 2];
}

}  // namespace

TEST_CASE("track --forceps writes the jaw opening that analyze --gripper counts grasps from", "[server][forceps][track]") {
  const fs::path dir = fs::temp_directory_path() / "st_track_forceps_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const vision::PinholeCamera camera = vision::ForcepsCamera();
  vision::SaveCamera(camera, dir / "camera.yaml");
  const vision::LaparoscopeRenderer renderer(camera, vision::ForcepsTissue(31));
  const auto sequence = vision::ForcepsSequence(29, camera, kFrames, -1);
  std::vector<std::int64_t> t_us;
  std::vector<double> truth_rad;
  for (int f = 0; f < kFrames; ++f) {
    std::ostringstream name;
    name << "f" << std::setw(4) << std::setfill('0') << f << ".png";
    cv::imwrite((dir / "frames" / name.str()).string(), renderer.Render(sequence[static_cast<size_t>(f)].spec).image);
    t_us.push_back(static_cast<std::int64_t>(std::llround(f * 1e6 / 30.0)));
    truth_rad.push_back(sequence[static_cast<size_t>(f)].truth.opening_rad);
  }
  const auto track = testing::RunCli("track --forceps --camera " + (dir / "camera.yaml").string() + " --frames " + (dir / "frames").string() +
                                     " --out " + (dir / "forceps.csv").string());
  INFO(track.out);
  REQUIRE(track.exit_code == 0);
  const analytics::GripperSignal signal = server::ReadForcepsGripper(dir / "forceps.csv");
  REQUIRE(signal.t_us.size() == static_cast<size_t>(kFrames));
  std::vector<double> error_deg;
  for (int f = 0; f < kFrames; ++f)
    if (std::isfinite(signal.opening_rad[static_cast<size_t>(f)]))
      error_deg.push_back(std::abs(signal.opening_rad[static_cast<size_t>(f)] - truth_rad[static_cast<size_t>(f)]) * 180.0 / M_PI);
  WARN("track --forceps: found " << error_deg.size() << "/" << kFrames << ", opening error median " << Median(error_deg) << " deg");
  // Every part stays in view, so the tracker must keep it (the figures allow 10 % of misses).
  CHECK(error_deg.size() >= static_cast<size_t>(0.9 * kFrames));
  // The issue asks 5 degrees median over many sequences; one sequence gets twice that, the CSV must carry
  // the tracker's opening, not reproduce the evaluation.
  CHECK(Median(error_deg) <= 10.0);

  // One port whose tip moves on a circle, 30 Hz, on the frames' clock.
  {
    std::ofstream out(dir / "tool.csv");
    server::WriteToolCsvHeader(out);
    for (int f = 0; f < kFrames; ++f) {
      server::ToolRow row;
      row.frame = f;
      row.sample.t_us = t_us[static_cast<size_t>(f)];
      row.sample.port = "P1";
      row.sample.code = "red+blue";
      row.sample.instrument = "Maryland grasper";
      row.sample.tip_in_room_mm = Eigen::Vector3d(30 * std::cos(0.05 * f), 30 * std::sin(0.05 * f), 100);
      row.sample.confidence = 1;
      server::WriteToolCsvRow(out, row);
    }
  }
  const analytics::GraspMetrics truth = analytics::ComputeGrasps(t_us, truth_rad);
  REQUIRE(truth.grasps == 1);
  const auto analyze = testing::RunCli("analyze --gripper " + (dir / "forceps.csv").string() + " " + (dir / "tool.csv").string());
  INFO(analyze.out);
  REQUIRE(analyze.exit_code == 0);
  const auto json = nlohmann::json::parse(analyze.out.substr(analyze.out.find('{')));
  CHECK(json.at("gripper_samples").get<int>() >= static_cast<int>(0.9 * kFrames));
  const auto& summary = json.at("summary");
  WARN("analyze --gripper: " << summary.at("grasps").get<double>() << " grasp(s), " << summary.at("grasp_time_s").get<double>()
                             << " s; truth 1 grasp, " << truth.grasp_time_s << " s");
  CHECK(summary.at("grasps").get<double>() == 1);
  // The opening passes the hysteresis thresholds (10 and 20 degrees) at about 1.8 degrees a frame, so the
  // issue's 5 degrees of opening error move each end of the grasp by up to 3 frames: 0.2 s in all.
  CHECK(std::abs(summary.at("grasp_time_s").get<double>() - truth.grasp_time_s) <= 0.2);

  // A forceps CSV for another port, or a broken one, is refused by name.
  const auto wrong_port = testing::RunCli("analyze --gripper " + (dir / "forceps.csv").string() + " --gripper-port P9 " + (dir / "tool.csv").string());
  CHECK(wrong_port.exit_code != 0);
  CHECK(wrong_port.out.find("P9") != std::string::npos);
  {
    std::ofstream out(dir / "broken.csv");
    out << server::kForcepsCsvHeader << "\n0,0.0000,1,1,2,3,4,5,6,7,200,0.5\n";
  }
  const auto broken = testing::RunCli("analyze --gripper " + (dir / "broken.csv").string() + " " + (dir / "tool.csv").string());
  CHECK(broken.exit_code != 0);
  CHECK(broken.out.find("opening_deg") != std::string::npos);
  fs::remove_all(dir);
}
