// The vision bridge end to end: frames rendered by `smart-trocar simulate --scene trocar` (the renderer
// under the trocar issue's standard conditions: occluders, gain, colour temperature, blur, noise, JPEG)
// through the FrameProcessor made from the scene's rig.json text, as the store keeps a port's rig, and
// from its folder's poster.json, instruments.json and camera.yaml; then the same frames as a video upload
// (POST /api/v1/jobs) into a running session.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "server/ingest/camera_source.h"
#include "server/vision_bridge/vision_frame_processor.h"
#include "tests/server/run_cli.h"
#include "tests/server/service_fixture.h"
#include "tests/server/vision_bridge/pose_errors.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using st::server::vision_bridge::VisionBridge;
using st::server::vision_bridge::VisionBridgeOptions;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One simulated trocar sequence for every test of this file.
const fs::path& Scene() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("st-vision-bridge-" + std::to_string(::getpid()));
    fs::remove_all(d);
    const auto run = st::testing::RunCli("simulate --scene trocar --frames 40 --seed 11 --out " + d.string());
    if (run.exit_code != 0) throw std::runtime_error("simulate failed: " + run.out);
    return d;
  }();
  return dir;
}

Eigen::Isometry3d PoseOf(const json& j) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const auto& q = j["quaternion_wxyz"];
  t.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()).toRotationMatrix();
  const auto& p = j["position_mm"];
  t.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return t;
}

}  // namespace

TEST_CASE("the vision bridge turns rendered frames into poses and samples within the vision issues' bounds",
          "[server][vision_bridge]") {
  const fs::path dir = Scene();
  const json truth = json::parse(Slurp(dir / "truth.json"));
  VisionBridgeOptions options;
  options.folder = dir;
  const VisionBridge bridge(options);
  auto processor = bridge.make("P1", Slurp(dir / "rig.json"));
  auto frames = st::server::ingest::OpenImageFolder(dir / "frames", truth["fps"].get<double>());
  std::vector<double> rot_deg, pos_mm, tip_mm;
  int n = 0, valid = 0, readable = 0, right_code = 0, wrong_code = 0;
  const std::string code = truth["instrument"]["code"];
  while (auto frame = frames->next()) {
    const json& t = truth["frames"][static_cast<std::size_t>(n++)];
    const auto out = processor->process(*frame);
    REQUIRE(out.sample);
    if (out.pose) {
      ++valid;
      const auto tracked = st::testing::FromStored(*out.pose);
      rot_deg.push_back(st::testing::RotationErrorDeg(tracked, PoseOf(t["room_from_camera"])));
      pos_mm.push_back(st::testing::PositionErrorMm(tracked, PoseOf(t["room_from_camera"])));
    }
    // The disc is readable when most of its rim is in view (the disc tests' condition).
    if (!t["instrument"]["present"].get<bool>() || t["instrument"]["rim_visible_fraction"].get<double>() < 0.7) continue;
    ++readable;
    if (out.sample->code == code) ++right_code;
    else if (out.sample->present()) ++wrong_code;
    if (out.sample->code == code && out.sample->has_tip()) {
      const auto& tip = t["instrument"]["tip_mm"];
      tip_mm.push_back((out.sample->tip_in_room_mm - Eigen::Vector3d(tip[0], tip[1], tip[2])).norm());
    }
  }
  std::printf("vision bridge on simulated frames: poses %d/%d, rotation median %.3f p95 %.3f deg, position median %.2f p95 %.2f mm, "
              "code %d/%d right %d wrong, tip median %.2f p95 %.2f mm\n",
              valid, n, st::testing::QuantileOf(rot_deg, 0.5), st::testing::QuantileOf(rot_deg, 0.95), st::testing::QuantileOf(pos_mm, 0.5),
              st::testing::QuantileOf(pos_mm, 0.95), right_code, readable, wrong_code, st::testing::QuantileOf(tip_mm, 0.5),
              st::testing::QuantileOf(tip_mm, 0.95));
  INFO("poses " << valid << "/" << n << ", rotation median " << st::testing::QuantileOf(rot_deg, 0.5) << " p95 "
                << st::testing::QuantileOf(rot_deg, 0.95) << " deg, position median " << st::testing::QuantileOf(pos_mm, 0.5)
                << " p95 " << st::testing::QuantileOf(pos_mm, 0.95) << " mm; code " << right_code << "/" << readable
                << " right, " << wrong_code << " wrong; tip median " << st::testing::QuantileOf(tip_mm, 0.5) << " p95 "
                << st::testing::QuantileOf(tip_mm, 0.95) << " mm");
  CHECK(n == 40);
  CHECK(valid >= 0.95 * n);
  CHECK(st::testing::QuantileOf(rot_deg, 0.5) <= 0.05);
  CHECK(st::testing::QuantileOf(rot_deg, 0.95) <= 0.15);
  CHECK(st::testing::QuantileOf(pos_mm, 0.5) <= 1.0);
  CHECK(st::testing::QuantileOf(pos_mm, 0.95) <= 3.0);
  CHECK(readable >= 10);
  CHECK(right_code >= 0.9 * readable);
  CHECK(wrong_code == 0);
  CHECK(st::testing::QuantileOf(tip_mm, 0.5) <= 2.0);
  CHECK(st::testing::QuantileOf(tip_mm, 0.95) <= 5.0);
}

TEST_CASE("a stored rig that names a missing camera or another port is refused with its reason", "[server][vision_bridge]") {
  VisionBridgeOptions options;
  options.folder = Scene();
  const VisionBridge bridge(options);
  const std::string rig = Slurp(Scene() / "rig.json");
  CHECK_THROWS_WITH(bridge.make("P2", rig), Catch::Contains("port P2") && Catch::Contains("names port 'P1'"));
  json other = json::parse(rig);
  other["camera"] = "no-such-camera.yaml";
  CHECK_THROWS_AS(bridge.make("P1", other.dump()), std::invalid_argument);
  CHECK_THROWS_WITH(bridge.make("P1", "{"), Catch::Contains("rig of port P1"));
  VisionBridgeOptions empty;
  CHECK_THROWS_WITH(VisionBridge(empty), Catch::Contains("vision folder"));
}

TEST_CASE("a video upload runs through the vision pipeline into its session (POST /api/v1/jobs)", "[server][vision_bridge]") {
  const fs::path dir = Scene();
  VisionBridgeOptions options;
  options.folder = dir;
  st::server::api::ServiceParts parts;
  parts.frame_processors = VisionBridge::Factory(std::make_shared<const VisionBridge>(options));
  st::testing::TestService svc({}, std::move(parts));
  const auto room = svc.store().create_room("OR video");
  svc.store().create_port(room, "P1", Slurp(dir / "rig.json"));
  const auto type = svc.store().create_procedure_type("video test", 600);
  const auto created = svc.post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room}, {"procedure_type", type}});
  REQUIRE(created.status == 201);
  const auto id = created.body["id"].get<std::int64_t>();
  REQUIRE(svc.post("/api/v1/sessions/" + std::to_string(id) + "/start", json::object()).status == 200);

  // The rendered frames as a recording: Motion-JPEG in AVI, which OpenCV writes and reads without FFmpeg.
  const fs::path video = svc.dir() / "recording.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(640, 480));
    REQUIRE(writer.isOpened());
    for (int k = 0; k < 40; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", k);
      writer.write(cv::imread((dir / "frames" / name).string()));
    }
  }
  const auto upload = svc.request("POST", "/api/v1/jobs?session=" + std::to_string(id) + "&port=P1", "admin", Slurp(video),
                                  "application/octet-stream");
  REQUIRE(upload.status == 202);
  const auto job = upload.body["id"].get<std::int64_t>();
  std::string state;
  for (int k = 0; k < 600 && state != "done" && state != "failed"; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    state = svc.get("/api/v1/jobs/" + std::to_string(job)).body["state"].get<std::string>();
  }
  REQUIRE(state == "done");
  const json truth = json::parse(Slurp(dir / "truth.json"));
  const auto samples = svc.store().read_samples(id);
  const auto poses = svc.store().read_poses(id, "P1");
  CHECK(samples.size() == 40);
  CHECK(poses.size() >= 38);
  int right = 0;
  for (const auto& s : samples) right += s.code == truth["instrument"]["code"].get<std::string>();
  CHECK(right >= 30);
}
