// `smart-trocar track --forceps` and `analyze --gripper` end to end: five seconds of a rendered grasper whose
// jaws open and close once (0.45 (1 - cos(2 pi t / 3 s)) rad), tracked from a folder of frames into the
// forceps CSV; its opening is then the gripper signal of the trial's one port, which must show the one grasp
// the true opening makes, timed within a few frames. Bad gripper input is refused by name. Then the same
// five seconds with a Maryland dissector (clevis, tapered jaws), tracked with its catalogue geometry given on
// the command line and with the toy's defaults: the geometry must reach the tracker's stages.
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
#include "vision/forceps/instrument_geometry.h"

namespace fs = std::filesystem;
using namespace st;

namespace {

constexpr int kFrames = 150;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[v.size() / 2];
}

// Renders the sequence's frames into dir/frames as PNGs and writes dir/camera.yaml; returns the true openings.
std::vector<double> RenderFrames(const fs::path& dir, const std::vector<vision::ForcepsSequenceFrame>& sequence, const vision::PinholeCamera& camera) {
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  vision::SaveCamera(camera, dir / "camera.yaml");
  const vision::LaparoscopeRenderer renderer(camera, vision::ForcepsTissue(31));
  std::vector<double> truth_rad;
  for (size_t f = 0; f < sequence.size(); ++f) {
    std::ostringstream name;
    name << "f" << std::setw(4) << std::setfill('0') << f << ".png";
    cv::imwrite((dir / "frames" / name.str()).string(), renderer.Render(sequence[f].spec).image);
    truth_rad.push_back(sequence[f].truth.opening_rad);
  }
  return truth_rad;
}

// The opening errors, deg, of the frames the forceps CSV found.
std::vector<double> OpeningErrorsDeg(const fs::path& csv, const std::vector<double>& truth_rad) {
  const analytics::GripperSignal signal = server::ReadForcepsGripper(csv);
  REQUIRE(signal.t_us.size() == truth_rad.size());
  std::vector<double> error_deg;
  for (size_t f = 0; f < truth_rad.size(); ++f)
    if (std::isfinite(signal.opening_rad[f])) error_deg.push_back(std::abs(signal.opening_rad[f] - truth_rad[f]) * 180.0 / M_PI);
  return error_deg;
}

// Share of the frames whose both tips in the forceps CSV lie within 10 px of the truth (either labelling, the
// one of less total error, as eval forceps scores), over all frames: a lost frame counts as a miss.
double BothTipsWithin10PxShare(const fs::path& csv, const std::vector<vision::ForcepsSequenceFrame>& sequence) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  int hits = 0;
  for (size_t f = 0; f < sequence.size() && std::getline(in, line); ++f) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() < 7 || cells[2] != "1") continue;
    const Eigen::Vector2d l(std::stod(cells[3]), std::stod(cells[4])), r(std::stod(cells[5]), std::stod(cells[6]));
    const Eigen::Vector2d &tl = sequence[f].truth.left_tip_px, &tr = sequence[f].truth.right_tip_px;
    const bool swap = (l - tr).norm() + (r - tl).norm() < (l - tl).norm() + (r - tr).norm();
    const double el = ((swap ? r : l) - tl).norm(), er = ((swap ? l : r) - tr).norm();
    hits += el <= 10 && er <= 10;
  }
  return static_cast<double>(hits) / static_cast<double>(sequence.size());
}

}  // namespace

TEST_CASE("track --forceps writes the jaw opening that analyze --gripper counts grasps from", "[server][forceps][track]") {
  const fs::path dir = fs::temp_directory_path() / "st_track_forceps_test";
  const vision::PinholeCamera camera = vision::ForcepsCamera();
  const std::vector<double> truth_rad = RenderFrames(dir, vision::ForcepsSequence(29, camera, kFrames, -1), camera);
  std::vector<std::int64_t> t_us;
  for (int f = 0; f < kFrames; ++f) t_us.push_back(static_cast<std::int64_t>(std::llround(f * 1e6 / 30.0)));
  const auto track = testing::RunCli("track --forceps --camera " + (dir / "camera.yaml").string() + " --frames " + (dir / "frames").string() +
                                     " --out " + (dir / "forceps.csv").string());
  INFO(track.out);
  REQUIRE(track.exit_code == 0);
  const std::vector<double> error_deg = OpeningErrorsDeg(dir / "forceps.csv", truth_rad);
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

TEST_CASE("track --forceps follows a Maryland dissector given its geometry", "[server][forceps][track]") {
  const fs::path dir = fs::temp_directory_path() / "st_track_forceps_dissector_test";
  const vision::PinholeCamera camera = vision::ForcepsCamera();
  const auto sequence = vision::ForcepsSequence(29, camera, kFrames, -1, vision::MarylandDissectorAppearance());
  const std::vector<double> truth_rad = RenderFrames(dir, sequence, camera);
  const vision::ForcepsInstrumentGeometry g = vision::InstrumentGeometryOf(sequence.front().spec.instruments.front());
  REQUIRE(g.clevis_length_mm > 0);
  std::ostringstream geometry;
  geometry << " --jaw-length-mm " << g.jaw_length_mm << " --shaft-diameter-mm " << 2 * g.shaft_radius_mm << " --clevis-mm " << g.clevis_length_mm
           << " --jaw-joint-radius-mm " << g.jaw_radius_at_joint_mm << " --jaw-tip-radius-mm " << g.jaw_radius_at_tip_mm;
  const auto run = [&](const std::string& geometry_args, const fs::path& csv) {
    const auto track = testing::RunCli("track --forceps --camera " + (dir / "camera.yaml").string() + " --frames " + (dir / "frames").string() +
                                       geometry_args + " --out " + csv.string());
    INFO(track.out);
    REQUIRE(track.exit_code == 0);
  };
  run(geometry.str(), dir / "forceps.csv");
  run("", dir / "forceps_toy_geometry.csv");
  const std::vector<double> error_deg = OpeningErrorsDeg(dir / "forceps.csv", truth_rad);
  const double tips_share = BothTipsWithin10PxShare(dir / "forceps.csv", sequence);
  const double toy_geometry_share = BothTipsWithin10PxShare(dir / "forceps_toy_geometry.csv", sequence);
  WARN("track --forceps (Maryland dissector): found " << error_deg.size() << "/" << kFrames << ", opening error median " << Median(error_deg)
                                                      << " deg, both tips within 10 px in " << tips_share << " of the frames ("
                                                      << toy_geometry_share << " given the toy's geometry)");
  // As for the toy above: the parts stay in view, and the CSV carries the tracker's opening.
  CHECK(error_deg.size() >= static_cast<size_t>(0.9 * kFrames));
  CHECK(Median(error_deg) <= 10.0);
  // The geometry must reach the tracker's stages: the tip refinement backs off by the jaw's radius at the
  // tip and the joint lies a clevis ahead of the shaft's end, so the dissector's own geometry places its
  // tips better than the toy's defaults, by more than the few frames (5 %) luck moves on one sequence.
  CHECK(tips_share >= toy_geometry_share + 0.05);
  fs::remove_all(dir);
}
