// schema/openapi.yaml describes every route: the server's route table and the spec hold the same set of
// (method, path), every operation documents its roles and a 2xx response with a schema, and error
// responses of the spec match the catalogue's shape. Live responses are checked in api_flow_test.cpp.
#include <catch2/catch.hpp>

#include <set>

#include "tests/server/openapi_check.h"
#include "tests/server/service_fixture.h"

using st::testing::OpenApiSpec;
using st::testing::ValidateSchema;

TEST_CASE("every route is in schema/openapi.yaml and every spec route is served", "[server][openapi]") {
  st::testing::TestService t;
  std::set<std::string> served, specified;
  for (const auto& r : t.service().router().routes()) served.insert(r.method + " " + r.path);
  for (const auto& [path, ops] : OpenApiSpec()["paths"].items())
    for (const auto& [method, op] : ops.items()) {
      std::string m = method;
      for (auto& c : m) c = static_cast<char>(std::toupper(c));
      specified.insert(m + " " + path);
      INFO(m << " " << path);
      CHECK(op.contains("x-roles"));
      CHECK(op.contains("summary"));
      bool has_success = false;
      for (const auto& [code, response] : op["responses"].items())
        if (code[0] == '2') has_success = response.contains("content");
      CHECK(has_success);
    }
  for (const auto& r : served) {
    INFO("served but not in the spec: " << r);
    CHECK(specified.count(r) == 1);
  }
  for (const auto& r : specified) {
    INFO("in the spec but not served: " << r);
    CHECK(served.count(r) == 1);
  }
}

TEST_CASE("the spec's schemas resolve and the validator rejects what it should", "[server][openapi]") {
  const auto& schemas = OpenApiSpec()["components"]["schemas"];
  const nlohmann::json room = {{"id", 1}, {"name", "OR"}, {"created_at", "2026-01-01T00:00:00.000Z"}};
  CHECK(ValidateSchema(schemas["Room"], room) == "");
  CHECK(ValidateSchema(schemas["Room"], {{"id", "1"}, {"name", "OR"}, {"created_at", "x"}}) != "");
  CHECK(ValidateSchema(schemas["Room"], {{"name", "OR"}, {"created_at", "x"}}) != "");
  const st::server::api::ApiError error(st::server::api::ErrorCode::kBadField, "/x");
  CHECK(ValidateSchema(schemas["Error"], nlohmann::json::parse(error.body())) == "");
  nlohmann::json session = {{"id", 1}, {"kind", "surgery"}, {"room", 1}, {"procedure_type", nullptr}, {"task", "x"},
                            {"trainee", nullptr}, {"state", "created"}, {"created_at", "x"}, {"started_at", nullptr},
                            {"stopped_at", nullptr}};
  CHECK(ValidateSchema(schemas["Session"], session) != "");  // kind not in the enum
  session["kind"] = "training";
  CHECK(ValidateSchema(schemas["Session"], session) == "");
}
