// Storage faults (issue 12): a full disk and a truncated database file give clear errors and lose
// nothing that was acknowledged.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <iostream>

// service_fixture.h first: Eigen must come before httplib.h (its <resolv.h> defines _res).
#include "tests/server/service_fixture.h"
#include "server/store/sqlite_db.h"
#include "tests/server/reliability/full_disk_vfs.h"
#include "tests/server/run_cli.h"

using st::testing::TestService;

namespace {

std::string Scalar(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string out;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out;
}

long long RunningSession(TestService& t) {
  const auto room = t.post("/api/v1/rooms", {{"name", "OR disk"}});
  const auto session = t.post("/api/v1/sessions", {{"kind", "training"}, {"room", room.body["id"]}, {"task", "peg_transfer"}});
  REQUIRE(session.status == 201);
  const long long id = session.body["id"];
  REQUIRE(t.post("/api/v1/sessions/" + std::to_string(id) + "/start", nlohmann::json::object()).status == 200);
  return id;
}

}  // namespace

TEST_CASE("a full disk refuses batches with 507 storage_full, keeps every acknowledged one, and recovers",
          "[server][reliability][disk]") {
  st::testing::FullDiskVfs vfs;
  std::filesystem::path db;
  std::set<long long> acked;
  long long session = 0;
  {
    TestService t;
    db = t.dir() / "test.db";
    session = RunningSession(t);
    const std::string path = "/api/v1/sessions/" + std::to_string(session) + "/samples";
    for (long long seq = 0; seq < 10; ++seq)
      if (t.post(path, st::testing::SyntheticBatch("P1", seq, seq, 30), "device").status == 200) acked.insert(seq);
    REQUIRE(acked.size() == 10);
    vfs.set_full(true);
    for (long long seq = 10; seq < 15; ++seq) {
      const auto r = t.post(path, st::testing::SyntheticBatch("P1", seq, seq, 30), "device");
      INFO(r.text);
      CHECK(r.status == 507);
      CHECK(r.body["error"]["code"] == "storage_full");
    }
    // Other writes are refused the same way; reads go on.
    CHECK(t.post("/api/v1/rooms", {{"name", "while full"}}).status == 507);
    CHECK(t.get("/api/v1/sessions/" + std::to_string(session)).status == 200);
    CHECK(vfs.refused_writes() > 0);
    vfs.set_full(false);
    // Space is back: the refused batches go in when sent again, the service never stopped.
    for (long long seq = 10; seq < 15; ++seq) {
      const auto r = t.post(path, st::testing::SyntheticBatch("P1", seq, seq, 30), "device");
      CHECK(r.status == 200);
      if (r.status == 200) acked.insert(seq);
    }
    std::vector<long long> stored;
    for (const auto& s : t.store().read_samples(session)) stored.push_back(s.t_us / 1000000);
    CHECK(stored.size() == acked.size() * 30);
    // What is on disk, through a connection of its own while the service runs (WAL readers do not block).
    CHECK(Scalar(db.string(), "PRAGMA integrity_check") == "ok");
    CHECK(Scalar(db.string(), "SELECT COUNT(*) FROM ingest_batch WHERE session_id = " + std::to_string(session)) == "15");
    CHECK(Scalar(db.string(), "SELECT COUNT(*) FROM instrument_sample WHERE session_id = " + std::to_string(session)) ==
          std::to_string(15 * 30));
    CHECK(Scalar(db.string(), "SELECT COUNT(*) FROM room WHERE name = 'while full'") == "0");
    std::cout << "full disk: " << vfs.refused_writes() << " writes refused with SQLITE_FULL, 5 batches answered 507 "
              << "and committed once space was back, " << acked.size() << " acknowledged batches all present\n";
  }
}

TEST_CASE("a truncated database is refused at open with a clear error, never silently recreated",
          "[server][reliability][truncated]") {
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("st-trunc-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "t.db").string();
  {
    auto store = st::server::store::OpenSqliteStore(db);
    for (int i = 0; i < 300; ++i) store->create_room("room " + std::to_string(i) + std::string(200, 'x'));
  }  // closed: checkpointed into the main file, WAL gone
  REQUIRE(!std::filesystem::exists(db + "-wal"));
  const auto full_size = std::filesystem::file_size(db);
  REQUIRE(full_size > 8 * 4096);
  std::filesystem::resize_file(db, full_size / 2);

  try {
    st::server::store::OpenSqliteStore(db);
    FAIL("a truncated database opened");
  } catch (const st::server::store::StoreError& e) {
    CHECK_THAT(e.what(), Catch::Contains("is truncated") && Catch::Contains("restore it from a backup"));
  }
  // The command says so in one line and exits non-zero; the file is left as it was for recovery.
  const auto run = st::testing::RunCli("serve --db " + db + " --listen 127.0.0.1:0");
  CHECK(run.exit_code != 0);
  CHECK_THAT(run.out, Catch::Contains("truncated"));
  CHECK(std::filesystem::file_size(db) == full_size / 2);
  CHECK(!std::filesystem::exists(dir / "admin.token"));

  SECTION("a file that is not a database at all") {
    const std::string junk = (dir / "junk.db").string();
    std::ofstream(junk) << std::string(5000, 'j');
    CHECK_THROWS_WITH(st::server::store::OpenSqliteStore(junk), Catch::Contains("is not a SQLite database"));
    std::ofstream(junk, std::ios::trunc) << "tiny";
    CHECK_THROWS_WITH(st::server::store::OpenSqliteStore(junk), Catch::Contains("is not a SQLite database"));
  }
  std::filesystem::remove_all(dir);
}
