// smart-trocar bench service: the service's figures of issue 9 on loopback, with the durability of
// DESIGN.md (WAL, synchronous=FULL, acknowledged only after commit), printed as JSON:
//  1. sustained batched ingest over HTTP, instrument samples per second, against a baseline of the same
//     batches committed straight into the store (no HTTP, no JSON) in the same run, as a ratio;
//  2. p50/p99 latency of metrics and timeline reads with 50 concurrent keep-alive clients while ingest
//     runs;
//  3. 64 rooms x 4 ports at 30 Hz, each port posting 3 samples every 100 ms: achieved rate and the lag
//     from a batch's due time to its acknowledgement (falling behind shows as a growing lag).
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include "analytics/stats/summary.h"
#include "server/api/service.h"
#include "server/auth/tokens.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"

namespace {

using Clock = std::chrono::steady_clock;
using st::server::api::Service;

// prefix + n without operator+ on a temporary, which GCC 12 flags falsely (-Wrestrict).
std::string Name(const char* prefix, long long n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%lld", prefix, n);
  return buf;
}

// CPU seconds of this process (server and simulated clients together), user + system.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A batch of n samples of one port starting at t0_s, 30 Hz, as JSON text and as the parsed record.
// Formatted by hand: the simulated devices share the two cores with the server, and a JSON library
// would spend more of them building bodies than the server spends reading them.
std::string BatchJson(const std::string& port, std::int64_t seq, double t0_s, int n) {
  std::string out = "{\"port\":\"" + port + "\",\"seq\":" + std::to_string(seq) + ",\"samples\":[";
  out.reserve(static_cast<std::size_t>(n) * 160 + 64);
  char buf[256];
  for (int i = 0; i < n; ++i) {
    const double t = t0_s + i / 30.0, a = t * M_PI;
    std::snprintf(buf, sizeof buf,
                  "%s{\"t_s\":%.6f,\"instrument\":\"red+blue\",\"insertion_mm\":%.3f,\"tilt_deg\":12.5,"
                  "\"roll_deg\":30.0,\"tip_mm\":[%.3f,%.3f,1500.0],\"confidence\":0.97}",
                  i ? "," : "", t, 120.0 + 10 * std::sin(a), 50 * std::cos(a), 50 * std::sin(a));
    out += buf;
  }
  return out + "]}";
}

st::server::store::IngestBatch BatchRecord(st::server::store::Id session, const std::string& port, std::int64_t seq,
                                           double t0_s, int n) {
  st::server::store::IngestBatch b;
  b.session_id = session;
  b.port = port;
  b.seq = seq;
  b.body_sha256 = st::server::auth::Sha256Hex(port + std::to_string(seq));
  for (int i = 0; i < n; ++i) {
    const double t = t0_s + i / 30.0, a = t * M_PI;
    st::analytics::InstrumentSample s;
    s.port = port;
    s.t_us = static_cast<std::int64_t>(t * 1e6);
    s.code = "red+blue";
    s.insertion_mm = 120.0 + 10 * std::sin(a);
    s.tilt_deg = 12.5;
    s.roll_deg = 30;
    s.tip_in_room_mm = {50 * std::cos(a), 50 * std::sin(a), 1500.0};
    s.confidence = 0.97;
    b.samples.push_back(s);
  }
  return b;
}

struct Env {
  std::filesystem::path dir;
  std::unique_ptr<Service> service;
  std::string token;
  httplib::Headers auth() const { return {{"Authorization", "Bearer " + token}}; }
  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", service->port());
    c->set_keep_alive(true);
    c->set_tcp_nodelay(true);
    c->set_read_timeout(30, 0);
    return c;
  }
  nlohmann::json post(httplib::Client& c, const std::string& path, const nlohmann::json& body) const {
    auto r = c.Post(path.c_str(), auth(), body.dump(), "application/json");
    if (!r || r->status >= 300) throw std::runtime_error("bench setup: POST " + path + " failed");
    return nlohmann::json::parse(r->body);
  }
  long long running_session(httplib::Client& c, long long room) const {
    const auto id = post(c, "/api/v1/sessions", {{"kind", "training"}, {"room", room}, {"task", "bench"}})["id"].get<long long>();
    post(c, Name("/api/v1/sessions/", id) + "/start", nlohmann::json::object());
    return id;
  }
};

Env StartService(const std::filesystem::path& dir) {
  Env env;
  env.dir = dir;
  std::filesystem::create_directories(dir);
  st::server::config::ServiceConfig config;
  config.db_path = (dir / "bench.db").string();
  config.listen = "127.0.0.1:0";
  env.service = std::make_unique<Service>(config);
  env.service->start();
  std::int64_t id = 0;
  env.token = st::server::auth::CreateToken(env.service->store(), st::server::auth::Role::kAdmin, std::nullopt, "bench", &id);
  return env;
}

// Posts pre-serialised batches of `batch` samples from `threads` devices for `seconds`; samples/s.
double HttpIngest(const Env& env, long long session, int threads, int batch, double seconds, std::int64_t seq_base,
                  std::atomic<bool>* stop_early = nullptr) {
  std::atomic<long long> samples{0};
  std::atomic<bool> failed{false};
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      auto c = env.client();
      const std::string port = Name("D", k);
      const std::string path = Name("/api/v1/sessions/", session) + "/samples";
      for (std::int64_t seq = seq_base;; ++seq) {
        if (SecondsSince(t0) >= seconds || (stop_early && *stop_early)) break;
        const std::string body = BatchJson(port, seq, static_cast<double>(seq) * batch / 30.0, batch);
        auto r = c->Post(path.c_str(), env.auth(), body, "application/json");
        if (!r || r->status != 200) {
          failed = true;
          break;
        }
        samples += batch;
      }
    });
  for (auto& t : pool) t.join();
  if (failed) throw std::runtime_error("bench: an ingest post failed");
  return static_cast<double>(samples.load()) / SecondsSince(t0);
}

nlohmann::json Percentiles(std::vector<double> ms) {
  if (ms.empty()) return nullptr;
  return {{"n", ms.size()},
          {"p50_ms", st::analytics::Percentile(ms, 50)},
          {"p99_ms", st::analytics::Percentile(ms, 99)},
          {"max_ms", *std::max_element(ms.begin(), ms.end())}};
}

int BenchService(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench service [--seconds S] [--dir DIR]",
                     "Measures ingest throughput, read latency under load and 64 live rooms on loopback; prints JSON.");
  args.option("seconds", "S", "duration of each timed phase", "5")
      .option("dir", "DIR", "scratch folder for the databases (removed afterwards)",
              (std::filesystem::temp_directory_path() / "smart-trocar-bench").string())
      .option("readers", "N", "concurrent read clients", "50")
      .option("batch", "N", "samples per ingest post in the throughput phase", "2000")
      .option("devices", "N", "concurrent posting devices in the throughput phase", "8")
      .option("phases", "LIST", "which phases to run: ingest,reads,live", "ingest,reads,live");
  args.parse(argv);
  const double seconds = args.get_double("seconds");
  const int readers = static_cast<int>(args.get_int("readers"));
  if (!(seconds > 0) || readers < 1) throw st::cli::UsageError("--seconds and --readers must be positive");
  const std::filesystem::path dir = args.get("dir");
  std::filesystem::remove_all(dir);
  nlohmann::json out = {{"bench", "service"}, {"hardware_threads", std::thread::hardware_concurrency()},
                        {"durability", "WAL, synchronous=FULL, ack after commit"}};
  const int kBatch = static_cast<int>(args.get_int("batch"));
  if (kBatch < 1 || kBatch > 20000) throw st::cli::UsageError("--batch must be 1..20000");
  const int devices = static_cast<int>(args.get_int("devices"));
  if (devices < 1 || devices > 256) throw st::cli::UsageError("--devices must be 1..256");
  const std::string phases = args.get("phases");
  auto run = [&](const char* phase) { return phases.find(phase) != std::string::npos; };

  if (run("ingest")) {  // 1. Throughput: HTTP against the store alone.
    Env env = StartService(dir / "ingest");
    auto c = env.client();
    const auto room = env.post(*c, "/api/v1/rooms", {{"name", "bench"}})["id"].get<long long>();
    const auto direct_session = env.running_session(*c, room);
    auto& store = env.service->store();
    long long direct = 0;
    const auto t0 = Clock::now();
    std::vector<std::thread> pool;
    std::atomic<long long> direct_samples{0};
    for (int k = 0; k < devices; ++k)
      pool.emplace_back([&, k] {
        for (std::int64_t seq = 0; SecondsSince(t0) < seconds; ++seq) {
          store.commit_batch(BatchRecord(direct_session, Name("D", k), seq, seq * kBatch / 30.0, kBatch));
          direct_samples += kBatch;
        }
      });
    for (auto& t : pool) t.join();
    direct = direct_samples.load();
    const double direct_rate = static_cast<double>(direct) / SecondsSince(t0);
    const auto http_session = env.running_session(*c, room);
    const double cpu0 = ProcessCpuSeconds();
    const auto wall0 = Clock::now();
    const double http_rate = HttpIngest(env, http_session, devices, kBatch, seconds, 0);
    const double cpu_s = ProcessCpuSeconds() - cpu0;
    const double cpu_share = cpu_s / SecondsSince(wall0);
    const auto stored = store.count_samples(http_session);
    out["ingest"] = {{"batch_samples", kBatch},
                     {"devices", devices},
                     {"http_samples_per_s", http_rate},
                     {"store_direct_samples_per_s", direct_rate},
                     {"ratio_http_to_direct", http_rate / direct_rate},
                     {"stored_samples", stored},
                     // Cores this process got while posting (2 = the whole machine): the machine is shared.
                     {"process_cores_used", cpu_share},
                     // Committed samples per CPU second of this process (server and clients together).
                     {"http_samples_per_cpu_s", http_rate * SecondsSince(wall0) / cpu_s},
                     {"target_samples_per_s", 100000},
                     {"meets_target", http_rate >= 100000}};
    std::cerr << "bench service: ingest " << http_rate << " samples/s over HTTP\n";
  }

  if (run("reads")) {  // 2. Read latency under ingest.
    Env env = StartService(dir / "reads");
    auto c = env.client();
    const auto room = env.post(*c, "/api/v1/rooms", {{"name", "bench"}})["id"].get<long long>();
    // 20 stopped sessions of 4 ports x 60 s at 30 Hz, so that results exist to read.
    std::vector<long long> stopped;
    for (int s = 0; s < 20; ++s) {
      const auto id = env.running_session(*c, room);
      for (int p = 0; p < 4; ++p)
        for (int seq = 0; seq < 2; ++seq)
          c->Post((Name("/api/v1/sessions/", id) + "/samples").c_str(), env.auth(),
                  BatchJson(Name("P", p), seq, seq * 30.0, 900), "application/json");
      env.post(*c, Name("/api/v1/sessions/", id) + "/stop", nlohmann::json::object());
      stopped.push_back(id);
    }
    const auto ingest_session = env.running_session(*c, room);
    std::atomic<bool> done{false};
    double ingest_rate = 0;
    std::thread ingest([&] { ingest_rate = HttpIngest(env, ingest_session, 2, kBatch, seconds, 0, &done); });
    std::vector<std::vector<double>> metrics_ms(readers), timeline_ms(readers);
    std::vector<std::thread> pool;
    std::atomic<int> errors{0};
    const auto t0 = Clock::now();
    const double cpu0 = ProcessCpuSeconds();
    for (int k = 0; k < readers; ++k)
      pool.emplace_back([&, k] {
        auto cl = env.client();
        std::mt19937 rng(static_cast<unsigned>(k) + 1);
        for (int i = 0; SecondsSince(t0) < seconds; ++i) {
          const auto id = stopped[rng() % stopped.size()];
          const bool metrics = i % 2 == 0;
          const std::string path = Name("/api/v1/sessions/", id) + (metrics ? "/metrics" : "/timeline");
          const auto t = Clock::now();
          auto r = cl->Get(path.c_str(), env.auth());
          const double ms = SecondsSince(t) * 1e3;
          if (!r || r->status != 200) ++errors;
          (metrics ? metrics_ms : timeline_ms)[k].push_back(ms);
        }
      });
    for (auto& t : pool) t.join();
    const double cpu_share = (ProcessCpuSeconds() - cpu0) / SecondsSince(t0);
    done = true;
    ingest.join();
    std::vector<double> m, tl, all;
    for (auto& v : metrics_ms) m.insert(m.end(), v.begin(), v.end());
    for (auto& v : timeline_ms) tl.insert(tl.end(), v.begin(), v.end());
    all = m;
    all.insert(all.end(), tl.begin(), tl.end());
    const auto all_p = Percentiles(all);
    out["reads_under_ingest"] = {{"clients", readers},
                                 {"metrics", Percentiles(m)},
                                 {"timeline", Percentiles(tl)},
                                 {"all", all_p},
                                 {"reads_per_s", static_cast<double>(all.size()) / seconds},
                                 {"errors", errors.load()},
                                 {"concurrent_ingest_samples_per_s", ingest_rate},
                                 {"process_cores_used", cpu_share},
                                 {"target_p99_ms", 20},
                                 {"meets_target", all_p.is_object() && all_p["p99_ms"].get<double>() <= 20.0}};
    std::cerr << "bench service: reads p99 " << all_p.value("p99_ms", -1.0) << " ms\n";
  }

  if (run("live")) {  // 3. 64 rooms x 4 ports live at 30 Hz.
    Env env = StartService(dir / "live");
    auto c = env.client();
    // 64 device threads with 4 streams each: real rooms have one edge device per port, all independent.
    constexpr int kRooms = 64, kPorts = 4, kThreads = 64;
    constexpr double kPeriod = 0.1;  // each port posts 3 samples every 100 ms
    std::vector<long long> sessions;
    for (int r = 0; r < kRooms; ++r) {
      const auto room = env.post(*c, "/api/v1/rooms", {{"name", Name("OR ", r)}})["id"].get<long long>();
      sessions.push_back(env.running_session(*c, room));
    }
    std::vector<std::vector<double>> lag_ms(kThreads);
    std::atomic<long long> samples{0};
    std::atomic<int> errors{0}, retries{0}, connected{0};
    // Devices hold long-lived connections: every device connects (GET /healthz) before the clock
    // starts, so that connection set-up through httplib's listen backlog of 5 is not counted as lag.
    std::vector<std::unique_ptr<httplib::Client>> clients;
    for (int k = 0; k < kThreads; ++k) clients.push_back(env.client());
    std::vector<std::thread> warm;
    for (int k = 0; k < kThreads; ++k)
      warm.emplace_back([&, k] {
        if (auto r = clients[static_cast<std::size_t>(k)]->Get("/healthz"); r && r->status == 200) ++connected;
      });
    for (auto& t : warm) t.join();
    const auto t0 = Clock::now() + std::chrono::milliseconds(200);
    const double cpu0 = ProcessCpuSeconds();
    std::vector<std::thread> pool;
    for (int k = 0; k < kThreads; ++k)
      pool.emplace_back([&, k] {
        auto& cl = clients[static_cast<std::size_t>(k)];
        // This thread's streams: (room, port) pairs k, k + kThreads, ...
        std::vector<int> streams;
        for (int s = k; s < kRooms * kPorts; s += kThreads) streams.push_back(s);
        std::vector<std::int64_t> next(streams.size(), 0);
        for (;;) {
          // The stream whose next batch is due first.
          std::size_t best = 0;
          for (std::size_t i = 1; i < streams.size(); ++i)
            if (next[i] < next[best] || (next[i] == next[best] && streams[i] < streams[best])) best = i;
          const double due_s = static_cast<double>(next[best] + 1) * kPeriod;  // when its 3 samples exist
          if (due_s > seconds) break;
          const auto due = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due_s));
          std::this_thread::sleep_until(due);
          const int s = streams[best];
          const std::string path = Name("/api/v1/sessions/", sessions[s / kPorts]) + "/samples";
          const std::string body = BatchJson(Name("P", s % kPorts + 1), next[best], next[best] * kPeriod, 3);
          auto r = cl->Post(path.c_str(), env.auth(), body, "application/json");
          // A device resends a batch whose answer it lost: idempotent by seq, a 409 duplicate_batch
          // then says it was committed the first time.
          for (int attempt = 0; attempt < 3 && !r; ++attempt) {
            ++retries;
            r = cl->Post(path.c_str(), env.auth(), body, "application/json");
          }
          const bool acked = r && (r->status == 200 || (r->status == 409 && r->body.find("duplicate_batch") != std::string::npos));
          if (!acked) ++errors;
          else samples += 3;
          lag_ms[k].push_back(std::chrono::duration<double, std::milli>(Clock::now() - due).count());
          ++next[best];
        }
      });
    for (auto& t : pool) t.join();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu_share = (ProcessCpuSeconds() - cpu0) / elapsed;
    std::vector<double> lags;
    for (auto& v : lag_ms) lags.insert(lags.end(), v.begin(), v.end());
    const double expected = kRooms * kPorts * 30.0 * std::floor(seconds / kPeriod) * kPeriod;
    const auto p = Percentiles(lags);
    out["live_rooms"] = {{"rooms", kRooms},
                         {"ports_per_room", kPorts},
                         {"hz", 30},
                         {"post_period_s", kPeriod},
                         {"target_samples_per_s", kRooms * kPorts * 30},
                         {"achieved_samples_per_s", static_cast<double>(samples.load()) / elapsed},
                         {"elapsed_s", elapsed},
                         {"process_cores_used", cpu_share},
                         // Cores this process would need for the target rate at the CPU cost measured here
                         // (an extrapolation: valid only while the cost per sample stays flat).
                         {"cores_needed_for_target_estimate",
                          samples.load() > 0 ? cpu_share * (kRooms * kPorts * 30.0) /
                                                   (static_cast<double>(samples.load()) / elapsed)
                                             : 0.0},
                         {"samples_expected", expected},
                         {"samples_committed", samples.load()},
                         {"errors", errors.load()},
                         {"retries", retries.load()},
                         {"devices_connected_before_start", connected.load()},
                         {"ack_lag", p},
                         // How long after the last batch was due the last acknowledgement came: a service
                         // that falls behind ends later and later; one that keeps up ends within a period.
                         {"finished_late_s", elapsed - seconds},
                         {"ack_lag_p99_within_one_period", p.is_object() && p["p99_ms"].get<double>() < kPeriod * 1000},
                         // Keeps up: every sample committed, no errors, the backlog gone within 0.5 s of the end.
                         {"keeps_up", errors == 0 && samples.load() >= expected - 1 && elapsed - seconds < 0.5}};
    std::cerr << "bench service: live rooms lag p99 " << p.value("p99_ms", -1.0) << " ms\n";
  }
  std::filesystem::remove_all(dir);
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchService("bench", "service",
                                             "ingest rate, read latency under load, 64 live rooms (JSON)", BenchService);

}  // namespace
