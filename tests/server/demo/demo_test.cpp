// The demo for a short accelerated run: one operating room (four ports) and one skills-lab station, with
// procedures shortened and the lab's task cut to one transfer, until a procedure and a training session
// have both finished. Then: sessions, events, metrics and a cohort score exist in the store and on the
// API, the board and /healthz say the data are simulated, and what was stored came from tracking the
// rendered frames: poses, instrument codes and tips against the ground truth the frames were rendered
// from, at the same session times, within the vision issues' bounds.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include "server/demo/demo.h"
#include "server/demo/demo_setup.h"
#include "tests/server/service_fixture.h"
#include "tests/server/vision_bridge/pose_errors.h"

namespace {

using nlohmann::json;
using st::server::store::Id;

struct Errors {
  std::vector<double> rot_deg, pos_mm, tip_mm;
  int samples = 0, present = 0, right_code = 0, wrong_code = 0, empty_right = 0, empty = 0;
};

void Compare(const st::server::demo::Demo& demo, const st::server::demo::DemoWorld& world, st::server::store::Store& store,
             Id session, Errors& e) {
  std::set<std::string> ports;
  for (const auto& s : store.read_samples(session)) {
    ports.insert(s.port);
    const auto truth = demo.truth(session, s.port, s.t_us);
    REQUIRE(truth);
    ++e.samples;
    if (!truth->instrument) {
      ++e.empty;
      e.empty_right += !s.present();
      continue;
    }
    ++e.present;
    if (s.code == truth->code) ++e.right_code;
    else if (s.present()) ++e.wrong_code;
    if (s.code == truth->code && s.has_tip()) e.tip_mm.push_back((s.tip_in_room_mm - truth->tip_in_room()).norm());
  }
  for (const auto& port : ports) {
    std::vector<double> pos;
    for (const auto& p : store.read_poses(session, port)) {
      const auto truth = demo.truth(session, port, p.t_us);
      REQUIRE(truth);
      const Eigen::Isometry3d room_from_camera = truth->room_from_trocar * world.trocar_from_camera();
      e.rot_deg.push_back(st::testing::RotationErrorDeg(st::testing::FromStored(p), room_from_camera));
      e.pos_mm.push_back(st::testing::PositionErrorMm(st::testing::FromStored(p), room_from_camera));
      pos.push_back(e.pos_mm.back());
    }
    std::printf("session %lld port %s: %zu poses, position median %.2f p95 %.2f mm\n", static_cast<long long>(session),
                port.c_str(), pos.size(), st::testing::QuantileOf(pos, 0.5), st::testing::QuantileOf(pos, 0.95));
  }
}

}  // namespace

TEST_CASE("a short accelerated demo stores sessions, events, metrics and scores made by tracking rendered frames",
          "[server][demo]") {
  using namespace st::server;
  demo::DemoOptions options;
  options.rooms = 1;
  options.trainees = 1;
  options.stations = 1;
  options.speed = 10;
  options.port_fps = 8;
  options.procedure_scale = 0.02;
  options.transfers = 1;
  options.turnover_s = 0.5;
  options.log = false;
  config::ServiceConfig config;
  config.demo = true;
  // The fixture puts the database in its own folder; the demo's vision folder goes beside it.
  const auto folder = std::filesystem::temp_directory_path() / ("st-demo-test-" + std::to_string(::getpid()));
  const auto assets = demo::PrepareDemoAssets(folder);
  api::ServiceParts parts;
  parts.frame_processors = vision_bridge::VisionBridge::Factory(assets.bridge);
  parts.analyzer = demo::DemoAnalyzer(config, options);
  st::testing::TestService svc(config, std::move(parts));
  demo::Demo demo(svc.service(), assets.world, vision_bridge::VisionBridge::Factory(assets.bridge), options);
  demo.start();
  const auto t0 = std::chrono::steady_clock::now();
  while ((demo.finished("procedure").empty() || demo.finished("training").empty()) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(50))
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const json budget = demo.budget();
  demo.stop();
  INFO("budget " << budget.dump());
  REQUIRE(demo.finished("procedure").size() >= 1);
  REQUIRE(demo.finished("training").size() >= 1);

  // In the store.
  auto& store = svc.store();
  const Id procedure = demo.finished("procedure").front(), training = demo.finished("training").front();
  CHECK(store.get_session(procedure)->state == store::SessionState::kStopped);
  const auto events = store.list_events(procedure);
  int inserts = 0, removes = 0;
  for (const auto& ev : events) {
    inserts += ev.kind == "insertion";
    removes += ev.kind == "removal";
  }
  CHECK(inserts >= 3);
  CHECK(removes >= 3);
  const auto proc_result = store.get_result(procedure);
  REQUIRE(proc_result);
  CHECK(json::parse(proc_result->timeline_json).contains("procedure"));
  const auto train_result = store.get_result(training);
  REQUIRE(train_result);
  CHECK(json::parse(train_result->metrics_json)["engine"].is_object());
  CHECK(train_result->score.has_value());
  CHECK(json::parse(train_result->score_json)["method"] == "cohort");

  // On the API.
  CHECK(svc.get("/healthz", "").body["demo"] == true);
  const auto board = svc.get("/api/v1/board");
  CHECK(board.body["demo"] == true);
  CHECK(board.body["rooms"].size() == 2);
  const auto score = svc.get("/api/v1/sessions/" + std::to_string(training) + "/score");
  CHECK(score.status == 200);
  CHECK(score.body["score"].is_number());
  CHECK(svc.get("/api/v1/sessions/" + std::to_string(training) + "/metrics").status == 200);
  CHECK(svc.get("/api/v1/sessions/" + std::to_string(procedure) + "/timeline").status == 200);
  CHECK(svc.get("/api/v1/sessions/" + std::to_string(procedure) + "/events").body.dump().find("insertion") != std::string::npos);
  const auto trainee = store.get_session(training)->trainee_id;
  REQUIRE(trainee);
  const auto progress = svc.get("/api/v1/trainees/" + std::to_string(*trainee) + "/progress");
  CHECK(progress.status == 200);
  CHECK(progress.body.dump().find(std::to_string(training)) != std::string::npos);

  // From tracking rendered frames.
  Errors e;
  Compare(demo, *assets.world, store, procedure, e);
  Compare(demo, *assets.world, store, training, e);
  INFO("samples " << e.samples << " (" << e.present << " with an instrument): code right " << e.right_code << ", wrong "
                  << e.wrong_code << ", empty right " << e.empty_right << "/" << e.empty << "; poses " << e.rot_deg.size()
                  << ": rotation median " << st::testing::QuantileOf(e.rot_deg, 0.5) << " p95 "
                  << st::testing::QuantileOf(e.rot_deg, 0.95) << " deg, position median " << st::testing::QuantileOf(e.pos_mm, 0.5)
                  << " p95 " << st::testing::QuantileOf(e.pos_mm, 0.95) << " mm; tip median " << st::testing::QuantileOf(e.tip_mm, 0.5)
                  << " p95 " << st::testing::QuantileOf(e.tip_mm, 0.95) << " mm");
  std::printf("demo, stored against rendered truth: %d samples (%d with an instrument), code right %d wrong %d, empty right %d/%d; "
              "%zu poses, rotation median %.3f p95 %.3f deg, position median %.2f p95 %.2f mm; tip median %.2f p95 %.2f mm\n",
              e.samples, e.present, e.right_code, e.wrong_code, e.empty_right, e.empty, e.rot_deg.size(),
              st::testing::QuantileOf(e.rot_deg, 0.5), st::testing::QuantileOf(e.rot_deg, 0.95), st::testing::QuantileOf(e.pos_mm, 0.5),
              st::testing::QuantileOf(e.pos_mm, 0.95), st::testing::QuantileOf(e.tip_mm, 0.5), st::testing::QuantileOf(e.tip_mm, 0.95));
  std::printf("demo frame budget: %s\n", budget.dump().c_str());
  CHECK(e.samples >= 100);
  CHECK(e.rot_deg.size() >= 0.95 * e.samples);
  CHECK(st::testing::QuantileOf(e.rot_deg, 0.5) <= 0.05);
  CHECK(st::testing::QuantileOf(e.rot_deg, 0.95) <= 0.10);  // the trocar issue's bound
  CHECK(st::testing::QuantileOf(e.pos_mm, 0.5) <= 1.0);
  CHECK(st::testing::QuantileOf(e.pos_mm, 0.95) <= 2.0);     // the trocar issue's bound
  CHECK(e.right_code >= 0.95 * e.present);
  CHECK(e.wrong_code <= 0.01 * e.present);
  CHECK(e.empty_right >= 0.95 * e.empty);
  CHECK(st::testing::QuantileOf(e.tip_mm, 0.5) <= 2.0);   // the instrument issue's bounds
  CHECK(st::testing::QuantileOf(e.tip_mm, 0.95) <= 5.0);
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
}
