// `smart-trocar calibrate --pivot` end to end: 20 s of a trocar pivoting about a known incision, its
// camera poses with tracking noise and one frame in twenty misread by centimetres, written as a pose CSV;
// the command must find the incision within the 1 mm, drop the misread frames, and write a rig
// whose trocar origin is the incision. Sequences that cannot determine a pivot are refused by name.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "server/io/pose_csv.h"
#include "tests/support.h"
#include "vision/render/trocar_motion.h"
#include "vision/rig/rig.h"

namespace fs = std::filesystem;
using namespace st;

namespace {

int Run(const std::string& arguments, const fs::path& stdout_file, const fs::path& stderr_file) {
  const std::string cmd = (testing::binary_dir() / "smart-trocar").string() + " calibrate " + arguments + " > " + stdout_file.string() +
                          " 2> " + stderr_file.string();
  return std::system(cmd.c_str());
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WritePoses(const fs::path& path, const std::vector<Eigen::Isometry3d>& poses) {
  std::ofstream out(path);
  server::WritePoseCsvHeader(out);
  for (size_t i = 0; i < poses.size(); ++i) {
    server::PoseRow row;
    row.frame = static_cast<long long>(i);
    row.t_us = static_cast<std::int64_t>(i) * 33333;
    row.valid = true;
    row.room_from_camera = poses[i];
    row.rms_px = 0.2;
    row.points = 40;
    server::WritePoseCsvRow(out, row);
  }
}

}  // namespace

TEST_CASE("calibrate --pivot finds the incision, drops misread frames and writes the rig", "[server][pivot]") {
  const fs::path dir = fs::temp_directory_path() / "st_calibrate_pivot_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  vision::TrocarMotionOptions motion;
  motion.fps = 30;
  motion.seed = 4;
  const auto samples = vision::GenerateTrocarMotion(motion, 600);
  std::mt19937 rng(11);
  std::normal_distribution<double> position_noise(0.0, 0.3), angle_noise(0.0, 0.01 * M_PI / 180.0);  // a tracked pose's noise
  std::vector<Eigen::Isometry3d> poses;
  int misread = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    Eigen::Isometry3d pose = samples[i].room_from_trocar * trocar_from_camera;
    pose.translation() += Eigen::Vector3d(position_noise(rng), position_noise(rng), position_noise(rng));
    pose.linear() = (Eigen::AngleAxisd(angle_noise(rng), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(angle_noise(rng), Eigen::Vector3d::UnitY()) *
                     pose.linear())
                        .eval();
    if (i % 20 == 7) {  // a misread frame: centimetres off
      pose.translation() += Eigen::Vector3d(25, -15, 10);
      ++misread;
    }
    poses.push_back(pose);
  }
  WritePoses(dir / "poses.csv", poses);
  vision::Rig rig;
  rig.camera = vision::StandardTrocarCamera();
  rig.camera_file = "camera.yaml";
  vision::SaveCamera(rig.camera, dir / "camera.yaml");
  rig.trocar_from_camera = trocar_from_camera;
  rig.trocar_from_camera.translation() += Eigen::Vector3d(2, -3, 4);  // a rig measured with a ruler
  vision::SaveRig(rig, dir / "rig.json");

  REQUIRE(Run("--pivot " + (dir / "poses.csv").string() + " --rig " + (dir / "rig.json").string() + " --write-rig " +
                  (dir / "rig_fitted.json").string() + " --out " + (dir / "pivot.json").string(),
              dir / "out.json", dir / "err.txt") == 0);
  const auto result = nlohmann::json::parse(Slurp(dir / "out.json"));
  CHECK(result == nlohmann::json::parse(Slurp(dir / "pivot.json")));
  const Eigen::Vector3d pivot_in_room(result["pivot_in_room_mm"][0], result["pivot_in_room_mm"][1], result["pivot_in_room_mm"][2]);
  INFO("pivot in room " << pivot_in_room.transpose() << ", truth " << motion.pivot_in_room.transpose());
  CHECK((pivot_in_room - motion.pivot_in_room).norm() <= 1.0);
  CHECK(result["poses"] == 600);
  CHECK(result["poses_used"].get<int>() <= 600 - misread);
  CHECK(result["poses_used"].get<int>() >= 0.95 * (600 - misread));
  CHECK(result["rotation_range_deg"].get<double>() > 10.0);
  // The ruler's 5.4 mm error shows as the pivot's offset from the trocar origin, and the fitted rig removes it.
  const Eigen::Vector3d in_trocar(result["pivot_in_trocar_mm"][0], result["pivot_in_trocar_mm"][1], result["pivot_in_trocar_mm"][2]);
  CHECK(std::abs(in_trocar.norm() - Eigen::Vector3d(2, -3, 4).norm()) <= 1.0);
  const vision::Rig fitted = vision::LoadRig(dir / "rig_fitted.json");
  CHECK((fitted.trocar_from_camera.translation() - trocar_from_camera.translation()).norm() <= 1.0);
  CHECK(fitted.trocar_from_camera.linear().isApprox(rig.trocar_from_camera.linear(), 1e-9));

  SECTION("a sequence that hardly turns is refused with the reason") {
    std::vector<Eigen::Isometry3d> still(50, poses.front());
    for (size_t i = 0; i < still.size(); ++i) still[i].translation().x() += 0.01 * static_cast<double>(i);
    WritePoses(dir / "still.csv", still);
    CHECK(Run("--pivot " + (dir / "still.csv").string(), dir / "out2.json", dir / "err2.txt") != 0);
    CHECK(Slurp(dir / "err2.txt").find("turns by only") != std::string::npos);
  }
  SECTION("too few poses, a missing file and --write-rig without a rig are refused") {
    WritePoses(dir / "few.csv", std::vector<Eigen::Isometry3d>(poses.begin(), poses.begin() + 5));
    CHECK(Run("--pivot " + (dir / "few.csv").string(), dir / "out3.json", dir / "err3.txt") != 0);
    CHECK(Slurp(dir / "err3.txt").find("at least 10") != std::string::npos);
    CHECK(Run("--pivot " + (dir / "absent.csv").string(), dir / "out4.json", dir / "err4.txt") != 0);
    CHECK(Slurp(dir / "err4.txt").find("absent.csv") != std::string::npos);
    CHECK(Run("--pivot " + (dir / "poses.csv").string() + " --write-rig " + (dir / "x.json").string(), dir / "out5.json", dir / "err5.txt") != 0);
    CHECK(Slurp(dir / "err5.txt").find("--write-rig needs --rig") != std::string::npos);
    CHECK(!fs::exists(dir / "x.json"));
  }
  fs::remove_all(dir);
}
