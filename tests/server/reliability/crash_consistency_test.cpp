// Crash consistency (issue 12): `smart-trocar serve` is killed with SIGKILL at random moments (fixed seed)
// while devices post ingest batches as fast as they can, and restarted, at least 50 times. Devices behave
// as DESIGN.md says edge devices do: a batch without a reply is sent again (same port and seq) until it
// is acknowledged (200, or 409 duplicate_batch for one committed before the reply was lost). Afterwards:
// every acknowledged batch is stored exactly once with all its samples, no stored batch is partial (an
// unacknowledged batch is wholly present or wholly absent), no sample exists outside a batch, and
// PRAGMA integrity_check answers ok.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <atomic>
#include <iostream>
#include <map>
#include <mutex>
#include <random>

// service_fixture.h first: Eigen must come before httplib.h (its <resolv.h> defines _res).
#include "tests/server/service_fixture.h"
#include "tests/server/reliability/serve_process.h"

namespace {

constexpr int kSamplesPerBatch = 30;
constexpr int kDevices = 3;
constexpr int kKills = 55;

std::string IntegrityCheck(const std::string& db_path) {
  sqlite3* db = nullptr;
  std::string out;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    out = std::string("cannot open: ") + sqlite3_errmsg(db);
  } else {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) out += reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out;
}

// Rows of a two-integer-column query keyed by (port, seq).
std::map<std::pair<std::string, std::int64_t>, std::int64_t> Counts(const std::string& db_path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  std::map<std::pair<std::string, std::int64_t>, std::int64_t> out;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) == SQLITE_OK)
    while (sqlite3_step(s) == SQLITE_ROW)
      out[{reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), sqlite3_column_int64(s, 1)}] =
          sqlite3_column_int64(s, 2);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

std::string DevicePort(int d) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "P%d", d + 1);
  return buf;
}

}  // namespace

TEST_CASE("SIGKILL during heavy ingest, 55 times: acknowledged batches exactly once, none partial, integrity ok",
          "[server][reliability][crash]") {
  ST_SKIP_WITHOUT(st::testing::binary_dir() / "smart-trocar");
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("st-crash-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "crash.db").string();
  st::testing::ServeProcess server(db, st::testing::FreeLoopbackPort(), dir / "serve.log");
  REQUIRE(server.start());

  const std::string token = st::testing::TestService::ReadFile(dir / "admin.token");
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};
  httplib::Client admin("127.0.0.1", server.port());
  const auto room = nlohmann::json::parse(admin.Post("/api/v1/rooms", auth, R"({"name": "OR crash"})", "application/json")->body)["id"];
  const auto session = nlohmann::json::parse(admin.Post("/api/v1/sessions", auth,
                                                        nlohmann::json{{"kind", "training"}, {"room", room}, {"task", "peg_transfer"}}.dump(),
                                                        "application/json")->body)["id"].get<long long>();
  const std::string samples_path = "/api/v1/sessions/" + std::to_string(session) + "/samples";
  REQUIRE(admin.Post(("/api/v1/sessions/" + std::to_string(session) + "/start").c_str(), auth, "{}", "application/json")->status == 200);

  std::atomic<bool> stop{false}, drain{false};
  std::mutex mutex;
  std::map<std::string, std::vector<std::int64_t>> acked;  // per port, in order
  std::atomic<int> unexpected{0}, resent{0}, duplicates{0};
  std::vector<std::thread> devices;
  for (int d = 0; d < kDevices; ++d)
    devices.emplace_back([&, d] {
      const std::string port = DevicePort(d);
      std::int64_t seq = 0;
      bool retry = false;
      while (!stop) {
        if (drain && !retry) break;  // the last round: finish the batch in doubt, send no new ones
        httplib::Client c("127.0.0.1", server.port());
        c.set_connection_timeout(0, 200000);
        c.set_read_timeout(5, 0);
        const std::string body = st::testing::SyntheticBatch(port, seq, static_cast<double>(seq), kSamplesPerBatch).dump();
        auto r = c.Post(samples_path.c_str(), auth, body, "application/json");
        if (!r) {  // no acknowledgement: the same batch again once the server is back
          retry = true;
          ++resent;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        const bool duplicate = r->status == 409 && r->body.find("duplicate_batch") != std::string::npos;
        if (r->status == 200 || duplicate) {
          if (duplicate) ++duplicates;
          std::lock_guard lock(mutex);
          acked[port].push_back(seq);
          ++seq;
          retry = false;
        } else {
          ++unexpected;
          WARN("unexpected reply " << r->status << ": " << r->body);
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
    });

  std::mt19937 rng(12);
  std::uniform_int_distribution<int> uptime_ms(5, 90);
  int kills = 0;
  for (; kills < kKills; ++kills) {
    std::this_thread::sleep_for(std::chrono::milliseconds(uptime_ms(rng)));
    const int status = server.kill(SIGKILL);
    REQUIRE(WIFSIGNALED(status));
    if (kills % 20 == 19) CHECK(IntegrityCheck(db) == "ok");
    INFO("restart after kill " << kills + 1);
    REQUIRE(server.start());
  }
  drain = true;
  for (auto& t : devices) t.join();
  stop = true;
  CHECK(WIFEXITED(server.kill(SIGTERM)));

  CHECK(unexpected == 0);
  CHECK(IntegrityCheck(db) == "ok");
  const auto batches = Counts(db, "SELECT port, seq, COUNT(*) FROM ingest_batch GROUP BY port, seq");
  const auto declared = Counts(db, "SELECT port, seq, samples FROM ingest_batch");
  const auto stored = Counts(db, "SELECT port, t_us / 1000000, COUNT(*) FROM instrument_sample GROUP BY port, t_us / 1000000");
  std::size_t acked_total = 0;
  for (const auto& [port, seqs] : acked) {
    acked_total += seqs.size();
    for (std::size_t i = 0; i < seqs.size(); ++i) {
      INFO(port << " seq " << seqs[i]);
      CHECK(seqs[i] == static_cast<std::int64_t>(i));  // devices retried until acknowledged: no gaps
      const auto b = batches.find({port, seqs[i]});
      REQUIRE(b != batches.end());
      CHECK(b->second == 1);
    }
  }
  // Every stored batch, acknowledged or not, is whole; no sample lies outside a stored batch.
  for (const auto& [key, n] : declared) {
    INFO(key.first << " seq " << key.second);
    CHECK(n == kSamplesPerBatch);
    CHECK(stored.count(key) == 1);
    if (stored.count(key)) CHECK(stored.at(key) == kSamplesPerBatch);
  }
  for (const auto& [key, n] : stored) {
    INFO("samples without a batch: " << key.first << " " << key.second);
    CHECK(declared.count(key) == 1);
  }
  CHECK(acked_total > 100);
  CHECK(declared.size() == acked_total);
  std::cout << "crash consistency: " << kills << " SIGKILLs survived, " << acked_total << " acknowledged batches ("
            << acked_total * kSamplesPerBatch << " samples) checked, " << resent << " sends without reply retried, "
            << duplicates << " answered duplicate_batch, integrity_check ok\n";
  std::filesystem::remove_all(dir);
}
