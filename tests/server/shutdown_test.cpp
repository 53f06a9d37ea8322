// Clean shutdown on SIGTERM (issue 9): `smart-trocar serve` is sent SIGTERM while devices post batches;
// it exits 0, and afterwards every batch it acknowledged is in the database exactly once, with all of
// its samples (no half batches).
#include <catch2/catch.hpp>

#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <random>
#include <thread>

// service_fixture.h first: Eigen must come before httplib.h (its <resolv.h> defines _res).
#include "tests/server/service_fixture.h"
#include "tests/server/reliability/serve_process.h"
#include "tests/support.h"

namespace {

// GCC 12 warns falsely (-Wrestrict) on PortName(d); build the name without operator+.
std::string PortName(int d) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "P%d", d);
  return buf;
}

}  // namespace

TEST_CASE("SIGTERM during ingest: exit 0 and every acknowledged batch stored exactly once", "[server][shutdown]") {
  const auto exe = st::testing::binary_dir() / "smart-trocar";
  ST_SKIP_WITHOUT(exe);
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("st-sigterm-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "t.db").string();
  const int port = st::testing::FreeLoopbackPort();
  const std::string listen = "127.0.0.1:" + std::to_string(port);
  std::vector<std::string> args = {exe.string(), "serve", "--db", db, "--listen", listen};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) == 0);

  httplib::Client c("127.0.0.1", port);
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    if (auto r = c.Get("/healthz"); r && r->status == 200) up = true;
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  REQUIRE(up);
  const std::string token = st::testing::TestService::ReadFile(dir / "admin.token");
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};
  auto post = [&](httplib::Client& cl, const std::string& path, const nlohmann::json& body) {
    return cl.Post(path.c_str(), auth, body.dump(), "application/json");
  };
  const auto room = nlohmann::json::parse(post(c, "/api/v1/rooms", {{"name", "OR"}})->body)["id"];
  const auto session =
      nlohmann::json::parse(post(c, "/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "t"}})->body)["id"]
          .get<long long>();
  const std::string base = "/api/v1/sessions/" + std::to_string(session);
  REQUIRE(post(c, base + "/start", nlohmann::json::object())->status == 200);

  std::atomic<bool> stop{false};
  std::vector<std::vector<std::int64_t>> acked(4);
  std::vector<std::thread> devices;
  for (int d = 0; d < 4; ++d)
    devices.emplace_back([&, d] {
      httplib::Client cl("127.0.0.1", port);
      for (std::int64_t seq = 0; !stop; ++seq) {
        auto r = post(cl, base + "/samples", st::testing::SyntheticBatch(PortName(d), seq, seq, 30));
        if (!r) break;  // the server closed: no acknowledgement for this one
        if (r->status == 200) acked[d].push_back(seq);
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  REQUIRE(::kill(pid, SIGTERM) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  stop = true;
  for (auto& t : devices) t.join();
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);

  auto store = st::server::store::OpenSqliteStore(db);
  std::size_t acked_total = 0;
  for (const auto& a : acked) acked_total += a.size();
  CHECK(acked_total > 0);
  std::map<std::string, std::set<std::int64_t>> stored_seqs;
  std::map<std::pair<std::string, std::int64_t>, int> per_batch;
  for (const auto& s : store->read_samples(session)) ++per_batch[{s.port, s.t_us / 1000000}];
  for (const auto& [key, n] : per_batch) {
    CHECK(n == 30);  // whole batches only (batch seq k carries t in [k, k+1) s)
    stored_seqs[key.first].insert(key.second);
  }
  for (int d = 0; d < 4; ++d)
    for (const auto seq : acked[d]) CHECK(stored_seqs[PortName(d)].count(seq) == 1);
  WARN("SIGTERM test: " << acked_total << " acknowledged batches, all present");
  store.reset();
  std::filesystem::remove_all(dir);
}
