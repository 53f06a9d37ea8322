// A room's event stream starts with that room's board entry: its running session and live status, as
// the room page needs them before the first live message.
#include <catch2/catch.hpp>

#include "tests/server/service_fixture.h"

using st::testing::SyntheticBatch;
using st::testing::TestService;

TEST_CASE("a room's event stream opens with the room's running session and status", "[server][live]") {
  TestService t;
  const auto room = t.post("/api/v1/rooms", {{"name", "OR 9"}}).body["id"].get<long long>();
  t.post("/api/v1/rooms", {{"name", "OR 10"}});
  const auto type = t.post("/api/v1/procedure-types", {{"name", "chole"}, {"expected_duration_s", 2400}}).body["id"];
  const auto id =
      t.post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room}, {"procedure_type", type}}).body["id"].get<long long>();
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(id) + "/start", nlohmann::json::object()).status == 200);
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(id) + "/samples", SyntheticBatch("P1", 0, 0, 30), "device").status == 200);

  auto c = t.client();
  std::string text;
  c.Get(("/api/v1/rooms/" + std::to_string(room) + "/events").c_str(),
        {{"Authorization", "Bearer " + t.tokens.at("coordinator")}}, [&](const char* data, std::size_t n) {
          text.append(data, n);
          return text.find("event: snapshot\ndata: ") == std::string::npos || text.find("\n\n", text.find("event: snapshot")) == std::string::npos;
        });
  const auto at = text.find("data: ", text.find("event: snapshot"));
  REQUIRE(at != std::string::npos);
  const auto snapshot = nlohmann::json::parse(text.substr(at + 6, text.find('\n', at) - at - 6));
  REQUIRE(snapshot.is_object());
  CHECK(snapshot["id"] == room);
  CHECK(snapshot["session"] == id);
  REQUIRE(snapshot["status"].is_object());
  CHECK(snapshot["status"]["ports"].contains("P1"));
  // The procedure model's phase plan comes with the status, for the room page's timeline.
  REQUIRE(snapshot["status"]["plan"].is_array());
  CHECK(snapshot["status"]["plan"].size() >= 5);
}
