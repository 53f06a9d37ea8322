// The service configuration: a JSON file over the defaults, every mistake named.
#include <catch2/catch.hpp>

#include <fstream>
#include <random>

#include "server/config/config.h"

namespace config = st::server::config;

namespace {
std::filesystem::path WriteTemp(const std::string& text) {
  std::random_device rd;
  const auto p = std::filesystem::temp_directory_path() / ("st-config-" + std::to_string(rd()) + ".json");
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("config: defaults are DESIGN.md's, a file overrides them, cohort paths resolve beside the file",
          "[server][config]") {
  const config::ServiceConfig defaults;
  CHECK(defaults.listen == "127.0.0.1:8080");
  CHECK(defaults.Check() == "");
  const auto file = WriteTemp(R"({"db": "/var/lib/st/st.db", "listen": "0.0.0.0:9000", "http_threads": 64,
                                  "cohorts": {"peg_transfer": "cohorts/peg.json"}})");
  const auto c = config::LoadConfigFile(file);
  CHECK(c.db_path == "/var/lib/st/st.db");
  CHECK(c.listen == "0.0.0.0:9000");
  CHECK(c.http_threads == 64);
  CHECK(c.cohort_files.at("peg_transfer") == (file.parent_path() / "cohorts/peg.json").string());
  std::filesystem::remove(file);
}

TEST_CASE("config: unknown keys, wrong types, bad addresses and bad JSON are refused by name", "[server][config]") {
  for (const auto& [text, needle] : std::vector<std::pair<std::string, std::string>>{
           {R"({"bogus": 1})", "'bogus' is not a setting"},
           {R"({"http_threads": "many"})", "'http_threads' must be an integer"},
           {R"({"listen": "localhost"})", "listen must be HOST:PORT"},
           {R"({"listen": "127.0.0.1:99999"})", "listen port must be 0..65535"},
           {R"({"http_threads": 1})", "http_threads must be within 4..4096"},
           {"{\"db\": ", "not valid JSON"},
           // A number beyond double range makes the parser throw out_of_range, not parse_error (fuzz_config).
           {R"({"http_threads": 4e999})", "not valid JSON"},
           {"[1]", "must hold a JSON object"}}) {
    const auto file = WriteTemp(text);
    INFO(text);
    CHECK_THROWS_WITH(config::LoadConfigFile(file), Catch::Contains(needle));
    std::filesystem::remove(file);
  }
  CHECK_THROWS_AS(config::ParseListen("127.0.0.1:"), std::invalid_argument);
  CHECK(config::ParseListen("[::1]:8080").host == "[::1]");
}
