// smart-trocar track in trocar mode, end to end on a simulated sequence: frames and truth from
// `simulate`, poses from `track`, checked against the truth; and its refusals of bad input.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "server/io/pose_csv.h"
#include "server/run_cli.h"
#include "vision/geometry/ceiling_pose.h"

namespace fs = std::filesystem;
using st::testing::RunCli;

namespace {

fs::path SimulatedTrocarSequence() {
  static const fs::path dir = [] {
    // One folder per process: ctest runs the cases of this file in parallel processes.
    const fs::path d = fs::temp_directory_path() / ("st_track_trocar_test_" + std::to_string(getpid()));
    fs::remove_all(d);
    const auto run = RunCli("simulate --scene trocar --frames 12 --seed 3 --out " + d.string());
    INFO(run.out);
    REQUIRE(run.exit_code == 0);
    return d;
  }();
  return dir;
}

// Frame i's room_from_camera as simulate wrote it.
Eigen::Isometry3d TruthPose(const nlohmann::json& truth, std::size_t i) {
  const auto& t = truth["frames"][i]["room_from_camera"];
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(t["position_mm"][0], t["position_mm"][1], t["position_mm"][2]);
  p.linear() = Eigen::Quaterniond(t["quaternion_wxyz"][0], t["quaternion_wxyz"][1], t["quaternion_wxyz"][2],
                                  t["quaternion_wxyz"][3]).toRotationMatrix();
  return p;
}

}  // namespace

TEST_CASE("track writes one pose row per frame, close to the simulated truth", "[server][track]") {
  const fs::path d = SimulatedTrocarSequence();
  const fs::path out = d / "poses.csv";
  const auto run = RunCli("track --camera " + (d / "camera.yaml").string() + " --poster " + (d / "poster.json").string() +
                          " --frames " + (d / "frames").string() + " --out " + out.string());
  INFO(run.out);
  REQUIRE(run.exit_code == 0);
  std::ifstream in(out);
  const auto rows = st::server::ReadPoseCsv(in, out.string());
  const auto truth = nlohmann::json::parse(std::ifstream(d / "truth.json"));
  REQUIRE(rows.size() == truth["frames"].size());
  int valid = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(rows[i].frame == static_cast<long long>(i));
    if (!rows[i].valid) continue;
    ++valid;
    const Eigen::Isometry3d expected = TruthPose(truth, i);
    // Per-frame bounds an order looser than the medians: this checks the wiring, not accuracy.
    CHECK(st::vision::TranslationErrorMm(rows[i].room_from_camera, expected) < 5.0);
    CHECK(st::vision::RotationErrorRad(rows[i].room_from_camera, expected) * 180 / M_PI < 0.5);
  }
  CHECK(valid >= 11);
}

TEST_CASE("track refuses a frame size that differs from the camera file, and an invalid map", "[server][track]") {
  const fs::path d = SimulatedTrocarSequence();
  const fs::path small_camera = d / "small_camera.yaml";
  {
    std::ifstream in(d / "camera.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("image_width: 640"), 16, "image_width: 320");
    std::ofstream(small_camera) << text;
  }
  auto run = RunCli("track --camera " + small_camera.string() + " --poster " + (d / "poster.json").string() + " --frames " +
                    (d / "frames").string() + " --out " + (d / "never.csv").string());
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("640x480") && Catch::Contains("320x480"));
  CHECK_FALSE(fs::exists(d / "never.csv"));

  std::ofstream(d / "bad_poster.json") << "{\"units\": \"mm\", \"crosses\": 7}";
  run = RunCli("track --camera " + (d / "camera.yaml").string() + " --poster " + (d / "bad_poster.json").string() +
               " --frames " + (d / "frames").string() + " --out " + (d / "never.csv").string());
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("bad_poster.json"));
  CHECK_FALSE(fs::exists(d / "never.csv"));
}

TEST_CASE("track --markerless gives the rotation from the first frame without the poster's map", "[server][track]") {
  const fs::path d = SimulatedTrocarSequence();
  const fs::path out = d / "markerless.csv";
  const auto run = RunCli("track --camera " + (d / "camera.yaml").string() + " --markerless 80,60,480,360 --rig " +
                          (d / "rig.json").string() + " --frames " + (d / "frames").string() + " --out " + out.string());
  INFO(run.out);
  REQUIRE(run.exit_code == 0);
  std::ifstream in(out);
  const auto rows = st::server::ReadPoseCsv(in, out.string());
  const auto truth = nlohmann::json::parse(std::ifstream(d / "truth.json"));
  REQUIRE(rows.size() == truth["frames"].size());
  const Eigen::Isometry3d room_from_reference = TruthPose(truth, 0);
  int valid = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].valid) continue;
    ++valid;
    const Eigen::Isometry3d expected = room_from_reference.inverse() * TruthPose(truth, i);  // in the first frame's camera frame
    // The drift bound (0.5 degrees over 60 s) holds a fortiori over a few frames; the camera
    // centre follows from the rig's pivot, as exact as the rig.
    CHECK(st::vision::RotationErrorRad(rows[i].room_from_camera, expected) * 180 / M_PI < 0.1);
    CHECK(st::vision::TranslationErrorMm(rows[i].room_from_camera, expected) < 1.0);
  }
  CHECK(valid == static_cast<int>(rows.size()));

  auto refused = RunCli("track --camera " + (d / "camera.yaml").string() + " --markerless 80,60,480,360 --frames " +
                        (d / "frames").string() + " --out " + (d / "never.csv").string());
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.out, Catch::Contains("--rig"));
  refused = RunCli("track --camera " + (d / "camera.yaml").string() + " --markerless 80,60,480 --rig " + (d / "rig.json").string() +
                   " --frames " + (d / "frames").string() + " --out " + (d / "never.csv").string());
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.out, Catch::Contains("X,Y,W,H"));
  CHECK_FALSE(fs::exists(d / "never.csv"));
}
