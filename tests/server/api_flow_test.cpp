// The full flow of issue 9 on a server started on a loopback port: create a session, stream samples,
// stop, read metrics, score and timeline; every response checked against schema/openapi.yaml.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "tests/server/openapi_check.h"
#include "tests/server/service_fixture.h"

using st::testing::SyntheticBatch;
using st::testing::TestService;
using st::testing::ValidateResponse;

namespace {

// GET/POST through the fixture, requiring the status and a response that matches the spec.
nlohmann::json Expect(const st::testing::JsonReply& r, int status, const std::string& method, const std::string& path) {
  INFO(method << " " << path << " -> " << r.status << " " << r.text.substr(0, 300));
  REQUIRE(r.status == status);
  const auto problem = ValidateResponse(method, path, r.status, r.body);
  CHECK(problem == "");
  return r.body;
}

}  // namespace

TEST_CASE("full flow: create, start, stream samples, stop, read metrics, score and timeline", "[server][api]") {
  TestService t;
  const auto room = Expect(t.post("/api/v1/rooms", {{"name", "OR 1"}}), 201, "POST", "/api/v1/rooms");
  const auto type = Expect(t.post("/api/v1/procedure-types", {{"name", "cholecystectomy"}, {"expected_duration_s", 3600}}),
                           201, "POST", "/api/v1/procedure-types");
  const auto session = Expect(
      t.post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room["id"]}, {"procedure_type", type["id"]}}, "coordinator"),
      201, "POST", "/api/v1/sessions");
  const std::string base = "/api/v1/sessions/" + std::to_string(session["id"].get<long long>());
  Expect(t.post(base + "/start", nlohmann::json::object(), "coordinator"), 200, "POST", base + "/start");

  // 10 s of two ports at 30 Hz, one batch per second per port, posted by the device.
  const int seconds = 10;
  for (int s = 0; s < seconds; ++s) {
    for (const std::string port : {"P1", "P2"}) {
      const auto ack = Expect(t.post(base + "/samples", SyntheticBatch(port, s, s, 30, port == "P1" ? "red+blue" : "green+green"),
                                     "device"),
                              200, "POST", base + "/samples");
      CHECK(ack["samples"] == 30);
    }
  }
  CHECK(t.store().count_samples(session["id"]) == 2 * 30 * seconds);

  // While running: the board shows the room operating with both instruments in their ports.
  const auto board = Expect(t.get("/api/v1/board", "coordinator"), 200, "GET", "/api/v1/board");
  REQUIRE(board["rooms"].size() == 1);
  CHECK(board["rooms"][0]["session"] == session["id"]);
  // The procedure monitor has seen two instruments go in: the procedure is on and an end is predicted.
  CHECK(board["rooms"][0]["status"]["in_procedure"] == true);
  CHECK(board["rooms"][0]["status"]["phase"] != "idle");
  CHECK(board["rooms"][0]["status"]["ports"]["P1"] == "red+blue");
  CHECK(board["rooms"][0]["status"]["predicted_end_s"].is_number());
  const auto live = Expect(t.get(base + "/timeline"), 200, "GET", base + "/timeline");
  CHECK(live["live"] == true);
  // Results before the stop are "not ready", not empty numbers.
  Expect(t.get(base + "/metrics"), 409, "GET", base + "/metrics");

  Expect(t.post(base + "/stop", nlohmann::json::object(), "coordinator"), 200, "POST", base + "/stop");
  const auto metrics = Expect(t.get(base + "/metrics", "instructor"), 200, "GET", base + "/metrics");
  // The tip runs a 50 mm circle at 0.5 Hz: 157.08 mm/s. The path counts from the confirmed insertion
  // (3rd sample) to the last sample: 10 s - 3/30 s. Chords of a 0.105 rad step lose 0.05 %.
  const double expected_mm = 2 * M_PI * 50 * 0.5 * (seconds - 3.0 / 30);
  CHECK(metrics["metrics"]["ports"]["P1"]["path_length_mm"].get<double>() == Approx(expected_mm).epsilon(0.01));
  CHECK(metrics["metrics"]["ports"]["P1"]["insertions"] == 1);
  CHECK(metrics["metrics"]["duration_s"].get<double>() == Approx(seconds - 1.0 / 30).epsilon(1e-6));
  // The analytics engine's metrics sum both instruments' paths, each from its first sample.
  const double engine_expected_mm = 2 * (2 * M_PI * 50 * 0.5 * (seconds - 1.0 / 30));
  INFO(metrics["metrics"]["engine"].dump().substr(0, 600));
  CHECK(metrics["metrics"]["engine"]["summary"]["path_length_mm"].get<double>() == Approx(engine_expected_mm).epsilon(0.03));

  const auto score = Expect(t.get(base + "/score", "instructor"), 200, "GET", base + "/score");
  REQUIRE(score["score"].is_number());
  CHECK(score["score"].get<double>() >= 0.0);
  CHECK(score["score"].get<double>() <= 100.0);

  const auto timeline = Expect(t.get(base + "/timeline", "coordinator"), 200, "GET", base + "/timeline");
  CHECK(timeline["live"] == false);
  const auto& lane = timeline["timeline"]["ports"]["P2"];
  REQUIRE(lane.size() == 1);
  CHECK(lane[0]["code"] == "green+green");
  CHECK(lane[0]["from_s"].get<double>() == Approx(0.0).margin(1e-9));
  // The procedure monitor's replay: insertions of both instruments, the model it used.
  const auto& procedure = timeline["timeline"]["procedure"];
  CHECK(procedure["model"].is_string());
  int replayed_insertions = 0;
  for (const auto& e : procedure["events"]) replayed_insertions += e["kind"] == "insertion";
  CHECK(replayed_insertions == 2);

  const auto events = Expect(t.get(base + "/events"), 200, "GET", base + "/events");
  // Live events of a procedure come from the procedure monitor: one insertion per instrument.
  int insertions = 0;
  for (const auto& e : events["events"]) insertions += e["kind"] == "insertion";
  CHECK(insertions == 2);

  const auto trajectory = Expect(t.get(base + "/trajectory?port=P1&max_points=100"), 200, "GET", base + "/trajectory");
  CHECK(trajectory["total"] == 300);
  CHECK(trajectory["points"].size() == 100);
  CHECK(trajectory["stride"] == 3);
  // Without a port, max_points is shared by the ports, each decimated on its own: both hands stay in.
  const auto both = Expect(t.get(base + "/trajectory?max_points=100"), 200, "GET", base + "/trajectory");
  CHECK(both["total"] == 600);
  std::map<std::string, int> per_port;
  double last_t = -1;
  bool in_order = true;
  for (const auto& p : both["points"]) {
    ++per_port[p["port"].get<std::string>()];
    in_order = in_order && p["t_s"].get<double>() >= last_t;
    last_t = p["t_s"].get<double>();
  }
  CHECK(per_port["P1"] == 50);
  CHECK(per_port["P2"] == 50);
  CHECK(in_order);

  const auto report = Expect(t.get(base + "/report?format=json"), 200, "GET", base + "/report");
  CHECK(report["metrics"]["ports"]["P1"]["insertions"] == 1);
  CHECK(t.get(base + "/report?format=pdf").text.rfind("%PDF-", 0) == 0);  // formats: tests/server/report/

  const auto list = Expect(t.get("/api/v1/sessions?state=stopped&limit=10"), 200, "GET", "/api/v1/sessions");
  CHECK(list["sessions"].size() == 1);
  // Every accepted write is audited: 3 catalog/session writes + start + 20 batches + stop.
  const auto audit = Expect(t.get("/api/v1/audit?limit=1000"), 200, "GET", "/api/v1/audit");
  CHECK(audit["entries"].size() == 2 + 1 + 1 + 2 * seconds + 1);
}

TEST_CASE("training sessions show in the trainee's progress and paging returns every session once", "[server][api]") {
  TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "Skills lab"}}).body;
  std::vector<long long> ids;
  for (int i = 0; i < 5; ++i) {
    const auto s = t.post("/api/v1/sessions",
                          {{"kind", "training"}, {"room", room["id"]}, {"task", "peg_transfer"}, {"trainee", t.trainee_id}},
                          "instructor");
    REQUIRE(s.status == 201);
    ids.push_back(s.body["id"]);
  }
  const std::string base = "/api/v1/sessions/" + std::to_string(ids[0]);
  REQUIRE(t.post(base + "/start", nlohmann::json::object(), "instructor").status == 200);
  REQUIRE(t.post(base + "/samples", SyntheticBatch("P1", 0, 0, 90), "device").status == 200);
  REQUIRE(t.post(base + "/stop", nlohmann::json::object(), "instructor").status == 200);

  const auto progress = t.get("/api/v1/trainees/" + std::to_string(t.trainee_id) + "/progress", "trainee");
  REQUIRE(progress.status == 200);
  CHECK(ValidateResponse("GET", "/api/v1/trainees/1/progress", 200, progress.body) == "");
  REQUIRE(progress.body["sessions"].size() == 1);
  CHECK(progress.body["sessions"][0]["score"].is_number());

  std::vector<long long> seen;
  std::string after = "0";
  for (int page = 0; page < 10; ++page) {
    const auto r = t.get("/api/v1/sessions?limit=2&after=" + after, "trainee");
    REQUIRE(r.status == 200);
    for (const auto& s : r.body["sessions"]) seen.push_back(s["id"]);
    if (r.body["next_after"].is_null()) break;
    after = std::to_string(r.body["next_after"].get<long long>());
  }
  CHECK(seen == ids);
}
