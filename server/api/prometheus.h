// The service's Prometheus metrics: counters, gauges computed on scrape, and latency histograms, written
// in the text exposition format by /metrics.
// Thread-safety: Metrics is thread-safe (atomics and a mutex for the label maps).
#pragma once
#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace st::server::api {

class LatencyHistogram {
 public:
  static constexpr std::array<double, 12> kBoundsS = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.02,
                                                      0.05,   0.1,   0.25,   0.5,   1.0,  5.0};
  void observe(double seconds);
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::array<std::atomic<std::uint64_t>, kBoundsS.size() + 1> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_us_{0};
};

class Metrics {
 public:
  std::atomic<std::uint64_t> ingest_batches{0}, ingest_samples{0}, ingest_poses{0}, ingest_rejected{0},
      ingest_duplicates{0}, auth_failures{0};

  void count_request(const std::string& route, int status);
  LatencyHistogram& latency(const std::string& route);
  // A gauge read at scrape time (queue depths, subscribers).
  void gauge(const std::string& name, const std::string& help, std::function<double()> read);
  std::string exposition();

 private:
  std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, std::unique_ptr<LatencyHistogram>> latency_;
  struct Gauge {
    std::string help;
    std::function<double()> read;
  };
  std::map<std::string, Gauge> gauges_;
};

}  // namespace st::server::api
