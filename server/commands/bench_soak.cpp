// smart-trocar bench soak: a bounded soak of the whole service on loopback (issue 12). For M minutes:
// R live rooms whose ports post 3 samples every 100 ms (30 Hz, acknowledged only after commit), C board
// clients holding the board's event stream and reading GET /api/v1/board, and report downloads
// (format=json) of the rooms' sessions. Records the process's resident memory (RSS) every 10 s, every
// error, and p50/p99 latencies per kind of request; prints JSON. Memory is the whole process (service
// and simulated clients): flat means the service does not grow while its database does.
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <thread>

#include "server/api/service.h"
#include "server/auth/tokens.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"

namespace {

using Clock = std::chrono::steady_clock;

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// Latencies of one kind of request, from many threads, in a log-scale histogram (buckets 1% wide from
// 1 us): the soak measures memory, so its own bookkeeping must not grow with the number of requests.
// Percentiles are the upper edge of their bucket, within 1% of the exact value.
class Latencies {
 public:
  void add(double ms) {
    const double x = std::max(ms, kMinMs);
    const auto b = std::min<std::size_t>(kBuckets - 1, static_cast<std::size_t>(std::log(x / kMinMs) / std::log(kRatio)));
    std::lock_guard lock(mutex_);
    ++counts_[b];
    ++n_;
    max_ms_ = std::max(max_ms_, ms);
  }
  nlohmann::json summary() const {
    std::lock_guard lock(mutex_);
    if (n_ == 0) return {{"n", 0}};
    return {{"n", n_}, {"p50_ms", percentile(0.50)}, {"p99_ms", percentile(0.99)}, {"max_ms", max_ms_}};
  }

 private:
  static constexpr double kMinMs = 0.001, kRatio = 1.01;
  static constexpr std::size_t kBuckets = 2400;  // 1 us * 1.01^2400 > 10^4 s
  double percentile(double q) const {
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_)));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b)
      if ((seen += counts_[b]) >= rank) return std::min(max_ms_, kMinMs * std::pow(kRatio, static_cast<double>(b + 1)));
    return max_ms_;
  }
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> counts_ = std::vector<std::uint64_t>(kBuckets, 0);
  std::uint64_t n_ = 0;
  double max_ms_ = 0;
};

// One ingest body: n samples of a port at 30 Hz from t0_s, the tip on a slow circle.
std::string SoakBatch(const std::string& port, std::int64_t seq, double t0_s, int n) {
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const double t = t0_s + i / 30.0;
    samples.push_back({{"t_s", t},
                       {"instrument", "red+blue"},
                       {"insertion_mm", 110.0 + 5.0 * std::sin(t)},
                       {"tilt_deg", 8.0},
                       {"roll_deg", 20.0},
                       {"tip_mm", {40.0 * std::cos(0.5 * t), 40.0 * std::sin(0.5 * t), 1480.0}},
                       {"confidence", 0.96}});
  }
  return nlohmann::json{{"port", port}, {"seq", seq}, {"samples", samples}}.dump();
}

// "P" + n without operator+ on a temporary, which GCC 12 flags falsely (-Wrestrict).
std::string PortName(int n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "P%d", n);
  return buf;
}

double Ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

int BenchSoak(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench soak [--minutes M] [--rooms R] [--clients C] [--dir DIR]",
                     "Runs live rooms, board event-stream clients and report downloads against the service on "
                     "loopback for M minutes; prints memory at start and end, errors and latencies as JSON.");
  args.option("minutes", "M", "duration of the soak", "10")
      .option("rooms", "R", "live rooms, each with one running session", "64")
      .option("ports", "P", "posting ports per room (3 samples every 100 ms each)", "2")
      .option("clients", "C", "board clients on the board's event stream, each also reading GET /api/v1/board every 2 s", "20")
      .option("reports_per_s", "N", "report downloads (format=json) per second", "2")
      .option("dir", "DIR", "scratch folder for the database (removed afterwards)",
              (std::filesystem::temp_directory_path() / "smart-trocar-soak").string());
  args.parse(argv);
  const double minutes = args.get_double("minutes");
  const int rooms = static_cast<int>(args.get_int("rooms"));
  const int ports = static_cast<int>(args.get_int("ports"));
  const int clients = static_cast<int>(args.get_int("clients"));
  const double reports_per_s = args.get_double("reports_per_s");
  if (!(minutes > 0) || rooms < 1 || rooms > 512 || ports < 1 || ports > 8 || clients < 0 || clients > 200 ||
      !(reports_per_s >= 0))
    throw st::cli::UsageError("--minutes > 0, --rooms 1..512, --ports 1..8, --clients 0..200, --reports_per_s >= 0");
  const double seconds = minutes * 60.0;
  const std::filesystem::path dir = args.get("dir");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);

  st::server::config::ServiceConfig config;
  config.db_path = (dir / "soak.db").string();
  config.listen = "127.0.0.1:0";
  config.http_threads = std::max(128, rooms / 2 + clients * 2 + 16);
  auto service = std::make_unique<st::server::api::Service>(config);
  service->start();
  const std::string token =
      st::server::auth::CreateToken(service->store(), st::server::auth::Role::kAdmin, std::nullopt, "soak");
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};
  const int port = service->port();
  auto client = [port] {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
    c->set_keep_alive(true);
    c->set_tcp_nodelay(true);
    c->set_read_timeout(30, 0);
    return c;
  };
  auto setup = client();
  auto post = [&](const std::string& path, const nlohmann::json& body) {
    auto r = setup->Post(path.c_str(), auth, body.dump(), "application/json");
    if (!r || r->status >= 300) throw std::runtime_error("soak setup: POST " + path + " failed");
    return nlohmann::json::parse(r->body);
  };
  const auto procedure_type =
      post("/api/v1/procedure-types", {{"name", "soak cholecystectomy"}, {"expected_duration_s", 3600}})["id"];
  std::vector<long long> sessions;
  for (int r = 0; r < rooms; ++r) {
    const auto room = post("/api/v1/rooms", {{"name", "OR " + std::to_string(r + 1)}})["id"];
    const auto id = post("/api/v1/sessions", {{"kind", "procedure"}, {"room", room}, {"procedure_type", procedure_type}})["id"].get<long long>();
    post("/api/v1/sessions/" + std::to_string(id) + "/start", nlohmann::json::object());
    sessions.push_back(id);
  }

  std::atomic<bool> stop{false};
  std::atomic<long long> samples{0}, errors{0}, sse_messages{0}, sse_disconnects{0}, reports{0};
  Latencies ingest_ms, board_ms, report_ms;
  std::mutex error_mutex;
  std::map<std::string, long long> error_kinds;
  auto error = [&](const std::string& what) {
    ++errors;
    std::lock_guard lock(error_mutex);
    ++error_kinds[what];
  };
  const auto t0 = Clock::now();
  const auto end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));

  // Devices: one thread per 8 streams, each stream posting every 100 ms on its own schedule.
  constexpr double kPeriod = 0.1;
  const int streams = rooms * ports;
  const int device_threads = (streams + 7) / 8;
  std::vector<std::thread> threads;
  for (int k = 0; k < device_threads; ++k)
    threads.emplace_back([&, k] {
      auto c = client();
      std::vector<int> mine;
      for (int s = k; s < streams; s += device_threads) mine.push_back(s);
      std::vector<std::int64_t> seq(mine.size(), 0);
      for (;;) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < mine.size(); ++i)
          if (seq[i] < seq[best]) best = i;
        const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>((static_cast<double>(seq[best]) + 1) * kPeriod +
                                                                0.01 * (mine[best] % 10)));
        if (due >= end) break;
        std::this_thread::sleep_until(due);
        const int s = mine[best];
        const std::string path = "/api/v1/sessions/" + std::to_string(sessions[static_cast<std::size_t>(s / ports)]) + "/samples";
        const std::string body = SoakBatch(PortName(s % ports + 1), seq[best], seq[best] * kPeriod, 3);
        const auto sent = Clock::now();
        auto r = c->Post(path.c_str(), auth, body, "application/json");
        if (!r) r = c->Post(path.c_str(), auth, body, "application/json");  // lost reply: resend, idempotent
        const bool acked = r && (r->status == 200 || (r->status == 409 && r->body.find("duplicate_batch") != std::string::npos));
        if (acked) {
          samples += 3;
          ingest_ms.add(Ms(sent));
        } else {
          error(r ? "ingest " + std::to_string(r->status) : "ingest no reply");
        }
        ++seq[best];
      }
    });

  // Board clients: the board's event stream on one connection, GET /api/v1/board on another.
  for (int k = 0; k < clients; ++k) {
    threads.emplace_back([&] {
      while (!stop && Clock::now() < end) {
        httplib::Client c("127.0.0.1", port);
        c.set_read_timeout(30, 0);
        auto r = c.Get("/api/v1/board/events", auth,
                       [&](const httplib::Response& res) {
                         if (res.status != 200) error("board stream " + std::to_string(res.status));
                         return res.status == 200;
                       },
                       [&](const char* data, std::size_t n) {
                         for (std::size_t i = 0; i + 1 < n; ++i)
                           if (data[i] == '\n' && data[i + 1] == '\n') ++sse_messages;
                         return !stop.load();
                       });
        if (!stop && Clock::now() < end) {
          ++sse_disconnects;  // the stream ended while the soak still ran
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
      }
    });
    threads.emplace_back([&, k] {
      auto c = client();
      std::this_thread::sleep_for(std::chrono::milliseconds(100 * k));
      while (Clock::now() < end) {
        const auto sent = Clock::now();
        auto r = c->Get("/api/v1/board", auth);
        if (r && r->status == 200) board_ms.add(Ms(sent));
        else error(r ? "board " + std::to_string(r->status) : "board no reply");
        std::this_thread::sleep_for(std::chrono::seconds(2));
      }
    });
  }

  // Report downloads of random rooms' sessions.
  if (reports_per_s > 0)
    threads.emplace_back([&] {
      auto c = client();
      std::mt19937 rng(12);
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / reports_per_s));
      for (auto next = t0 + period; next < end; next += period) {
        std::this_thread::sleep_until(next);
        const auto id = sessions[rng() % sessions.size()];
        const auto sent = Clock::now();
        auto r = c->Get(("/api/v1/sessions/" + std::to_string(id) + "/report?format=json").c_str(), auth);
        if (r && r->status == 200 && nlohmann::json::accept(r->body)) {
          report_ms.add(Ms(sent));
          ++reports;
        } else {
          error(r ? "report " + std::to_string(r->status) : "report no reply");
        }
      }
    });

  // Memory every 10 s; the start figure once the load is running (after the first 10 s), so that it
  // counts the threads, connections and caches of the load itself.
  nlohmann::json rss = nlohmann::json::array();
  double rss_start = 0, rss_peak = 0;
  for (int tick = 1; Clock::now() < end; ++tick) {
    std::this_thread::sleep_until(std::min(end, t0 + std::chrono::seconds(10 * tick)));
    const double mb = RssMb();
    rss.push_back({{"t_s", std::chrono::duration<double>(Clock::now() - t0).count()}, {"rss_mb", mb}});
    if (tick == 1) rss_start = mb;
    rss_peak = std::max(rss_peak, mb);
    std::cerr << "bench soak: " << static_cast<int>(std::chrono::duration<double>(Clock::now() - t0).count()) << " s, "
              << samples.load() << " samples, " << errors.load() << " errors, RSS " << mb << " MB\n";
  }
  const double rss_end = RssMb();
  // Devices, board readers and report downloads end by the clock; event-stream clients hang up at their
  // next message or keep-alive (1 s) once stop is set. Only then does the service shut down, so that no
  // request of the soak meets a closing server.
  stop = true;
  for (auto& t : threads) t.join();
  service->shutdown();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  const long long stored = [&] {
    long long n = 0;
    for (const auto id : sessions) n += service->store().count_samples(id);
    return n;
  }();
  const double expected = static_cast<double>(streams) * 3.0 * std::floor(seconds / kPeriod - 1);
  nlohmann::json out = {
      {"bench", "soak"},
      {"minutes", minutes},
      {"elapsed_s", elapsed},
      {"rooms", rooms},
      {"ports_per_room", ports},
      {"board_clients", clients},
      {"samples_acknowledged", samples.load()},
      {"samples_stored", stored},
      {"samples_expected_about", expected},
      {"acknowledged_all_stored", stored == samples.load()},
      {"errors", errors.load()},
      {"error_kinds", error_kinds},
      {"event_stream_messages", sse_messages.load()},
      {"event_stream_disconnects", sse_disconnects.load()},
      {"reports_downloaded", reports.load()},
      {"latency", {{"ingest_ack", ingest_ms.summary()}, {"board_get", board_ms.summary()}, {"report_json", report_ms.summary()}}},
      {"rss_mb", {{"start_at_10s", rss_start}, {"end", rss_end}, {"peak", rss_peak}, {"growth", rss_end - rss_start}}},
      {"rss_series", rss},
      {"database_mb", static_cast<double>(std::filesystem::file_size(config.db_path)) / (1024.0 * 1024.0)}};
  service.reset();
  std::filesystem::remove_all(dir);
  std::cout << out.dump(2) << "\n";
  return errors.load() == 0 ? 0 : 1;
}

const st::cli::RegisterCommand kBenchSoak("bench", "soak",
                                          "live rooms, board streams and report downloads for M minutes (JSON)", BenchSoak);

}  // namespace
