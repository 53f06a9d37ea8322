// Live updates: a room's Server-Sent-Event stream and the board's carry the snapshot, then the events of
// committed batches; /healthz and /metrics answer without a token, /metrics in Prometheus text format.
#include <catch2/catch.hpp>

#include <thread>

#include "tests/server/service_fixture.h"

using st::testing::SyntheticBatch;
using st::testing::TestService;

namespace {

// Reads the stream until `needle` arrived or 5 s passed; returns what was read.
std::string ReadStreamUntil(const TestService& t, const std::string& path, const std::string& needle,
                            std::atomic<bool>* connected) {
  auto c = t.client();
  c.set_read_timeout(5, 0);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  c.Get(path.c_str(), {{"Authorization", "Bearer " + t.tokens.at("coordinator")}},
        [&](const char* data, std::size_t n) {
          text.append(data, n);
          if (text.find("event: snapshot") != std::string::npos) *connected = true;
          return text.find(needle) == std::string::npos && std::chrono::steady_clock::now() < deadline;
        });
  return text;
}

}  // namespace

TEST_CASE("room and board event streams deliver the snapshot, then live events of committed batches",
          "[server][live]") {
  TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "OR 5"}}).body["id"].get<long long>();
  const auto type = t.post("/api/v1/procedure-types", {{"name", "chole"}, {"expected_duration_s", 2400}}).body["id"];
  const auto id =
      t.post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room}, {"procedure_type", type}}).body["id"].get<long long>();
  const std::string base = "/api/v1/sessions/" + std::to_string(id);
  REQUIRE(t.post(base + "/start", nlohmann::json::object()).status == 200);

  std::atomic<bool> room_connected{false}, board_connected{false};
  std::string room_text, board_text;
  std::thread room_reader([&] {
    room_text = ReadStreamUntil(t, "/api/v1/rooms/" + std::to_string(room) + "/events", "\"insertion\"", &room_connected);
  });
  std::thread board_reader([&] { board_text = ReadStreamUntil(t, "/api/v1/board/events", "\"insertion\"", &board_connected); });
  for (int i = 0; i < 100 && !(room_connected && board_connected); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  REQUIRE(room_connected);
  REQUIRE(board_connected);
  REQUIRE(t.post(base + "/samples", SyntheticBatch("P1", 0, 0, 30), "device").status == 200);
  room_reader.join();
  board_reader.join();
  CHECK(room_text.find("event: snapshot") != std::string::npos);
  CHECK(room_text.find("event: event") != std::string::npos);
  CHECK(room_text.find("\"insertion\"") != std::string::npos);
  CHECK(board_text.find("\"insertion\"") != std::string::npos);
  // A data line is one JSON document naming room and session.
  const auto at = room_text.find("data: ", room_text.find("event: event"));
  const auto line = room_text.substr(at + 6, room_text.find('\n', at) - at - 6);
  const auto doc = nlohmann::json::parse(line);
  CHECK(doc["room"] == room);
  CHECK(doc["session"] == id);
}

TEST_CASE("/healthz and /metrics need no token and /metrics counts committed samples", "[server][live]") {
  TestService t;
  CHECK(t.get("/healthz", "").status == 200);
  const auto room = t.post("/api/v1/rooms", {{"name", "OR"}}).body["id"];
  const auto id = t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "t"}}).body["id"].get<long long>();
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(id) + "/start", nlohmann::json::object()).status == 200);
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(id) + "/samples", SyntheticBatch("P1", 0, 0, 45), "device").status == 200);
  const auto metrics = t.request("GET", "/metrics", "");
  REQUIRE(metrics.status == 200);
  CHECK(metrics.content_type.rfind("text/plain", 0) == 0);
  CHECK(metrics.text.find("\nst_ingest_samples_total 45\n") != std::string::npos);
  CHECK(metrics.text.find("st_http_request_seconds_bucket{route=\"POST /api/v1/sessions/{id}/samples\",le=\"+Inf\"} 1") !=
        std::string::npos);
  CHECK(metrics.text.find("# TYPE st_event_stream_clients gauge") != std::string::npos);
  // Tokens never show in the exposition.
  for (const auto& [role, token] : t.tokens) CHECK(metrics.text.find(token) == std::string::npos);
}
