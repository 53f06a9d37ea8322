// Bad input of issue 9: malformed JSON, wrong types, NaN and infinite numbers, out-of-range values,
// unknown ids, bodies over the limit and replayed batches each give a 4xx with the catalogue's code and
// message, and leave every table of the store exactly as it was.
#include <catch2/catch.hpp>

#include "server/api/errors.h"
#include "tests/server/service_fixture.h"

using st::testing::SyntheticBatch;
using st::testing::TestService;

namespace {

struct Case {
  std::string name, method, path, body;
  int status;
  std::string code, field;
};

std::string MessageOf(const std::string& code) {
  using st::server::api::ErrorCode;
  using st::server::api::Info;
  for (int i = 0; i <= static_cast<int>(ErrorCode::kUnavailable); ++i)
    if (code == Info(static_cast<ErrorCode>(i)).code) return Info(static_cast<ErrorCode>(i)).message;
  return "?";
}

}  // namespace

TEST_CASE("bad input gets the catalogue's 4xx and leaves the store unchanged", "[server][api][validation]") {
  st::server::config::ServiceConfig config;
  config.max_json_bytes = 64 * 1024;
  config.max_upload_bytes = 256 * 1024;
  TestService t(config);
  const auto room = t.post("/api/v1/rooms", {{"name", "OR 1"}}).body["id"].get<long long>();
  const auto session =
      t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "peg_transfer"}}).body["id"].get<long long>();
  const std::string samples = "/api/v1/sessions/" + std::to_string(session) + "/samples";
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(session) + "/start", nlohmann::json::object()).status == 200);
  const auto good = SyntheticBatch("P1", 1, 0, 30);
  REQUIRE(t.post(samples, good, "device").status == 200);

  auto with = [&](const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json b = SyntheticBatch("P1", 2, 1, 30);
    b[nlohmann::json::json_pointer(pointer)] = value;
    return b.dump();
  };
  const std::string big(100 * 1024, ' ');
  const std::vector<Case> cases = {
      {"malformed JSON", "POST", "/api/v1/sessions", "{\"kind\": \"training\", ", 400, "bad_json", ""},
      {"NaN is not JSON", "POST", samples, R"({"port": "P1", "seq": 5, "samples": [{"t_s": NaN, "confidence": 1}]})", 400,
       "bad_json", ""},
      {"wrong type", "POST", "/api/v1/sessions", R"({"kind": 5, "room": 1, "task": "x"})", 400, "bad_field", "/kind"},
      {"string for a number", "POST", samples, with("/samples/3/insertion_mm", "12"), 400, "bad_field",
       "/samples/3/insertion_mm"},
      {"infinite number", "POST", samples, [&] {
         std::string s = with("/samples/0/confidence", 0.5);
         return s.replace(s.find("0.5"), 3, "1e999");
       }(), 400, "not_finite", ""},
      {"confidence out of range", "POST", samples, with("/samples/7/confidence", 1.5), 400, "out_of_range",
       "/samples/7/confidence"},
      {"tilt out of range", "POST", samples, with("/samples/0/tilt_deg", 181), 400, "out_of_range", "/samples/0/tilt_deg"},
      {"not a unit quaternion", "POST", samples, with("/poses/0/quaternion_wxyz", {0.5, 0, 0, 0}), 400, "out_of_range",
       "/poses/0/quaternion_wxyz"},
      {"tip of two coordinates", "POST", samples, with("/samples/2/tip_mm", {1, 2}), 400, "bad_field", "/samples/2/tip_mm"},
      {"negative seq", "POST", samples, with("/seq", -1), 400, "out_of_range", "/seq"},
      {"unknown instrument colour", "POST", samples, with("/samples/0/instrument", "red+black"), 400, "bad_field",
       "/samples/0/instrument"},
      {"unknown field", "POST", samples, with("/extra", 1), 400, "unknown_field", "/extra"},
      {"missing field", "POST", "/api/v1/rooms", "{}", 400, "missing_field", "/name"},
      {"unknown session", "POST", "/api/v1/sessions/999999/samples", with("/seq", 3), 404, "not_found", "id"},
      {"unknown room reference", "POST", "/api/v1/sessions", R"({"kind": "training", "room": 4242, "task": "x"})", 422,
       "unknown_reference", "/room"},
      {"unknown session id", "GET", "/api/v1/sessions/424242", "", 404, "not_found", "id"},
      {"bad page size", "GET", "/api/v1/sessions?limit=0", "", 400, "bad_query", "limit"},
      {"body over the JSON limit", "POST", "/api/v1/rooms", "{\"name\": \"x\"" + big + "}", 413, "too_large", ""},
      {"body over the request limit", "POST", samples, std::string(300 * 1024, ' '), 413, "too_large", ""},
      {"replayed batch", "POST", samples, good.dump(), 409, "duplicate_batch", "/seq"},
      {"same seq, other content", "POST", samples, [&] {
         auto b = good;
         b["samples"][0]["confidence"] = 0.5;
         return b.dump();
       }(), 409, "seq_conflict", "/seq"},
      {"batch for a session not running", "POST", "/api/v1/sessions/" + std::to_string(session) + "/stop", "", 200, "", ""},
      {"after the stop", "POST", samples, with("/seq", 77), 409, "bad_state", ""},
  };
  for (const Case& c : cases) {
    const auto before = t.store().table_counts();
    const bool ingest = c.path == samples || c.path.find("/samples") != std::string::npos;
    const auto r = t.request(c.method, c.path, ingest ? "device" : "admin", c.body);
    INFO(c.name << ": " << r.status << " " << r.text.substr(0, 200));
    CHECK(r.status == c.status);
    if (c.status == 200) continue;  // the stop in the list sets up the last case
    REQUIRE(r.body.is_object());
    CHECK(r.body["error"]["code"] == c.code);
    CHECK(r.body["error"]["message"].get<std::string>().rfind(MessageOf(c.code), 0) == 0);
    if (!c.field.empty()) CHECK(r.body["error"].value("field", "") == c.field);
    CHECK(t.store().table_counts() == before);
  }
}
