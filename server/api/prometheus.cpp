#include "server/api/prometheus.h"

#include <cstdio>
#include <memory>

namespace st::server::api {

namespace {
std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

void LatencyHistogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < kBoundsS.size() && seconds > kBoundsS[i]) ++i;
  buckets_[i].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  sum_us_.fetch_add(static_cast<std::uint64_t>(seconds * 1e6), std::memory_order_relaxed);
}

void LatencyHistogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  std::uint64_t cumulative = 0;
  const std::string sep = labels.empty() ? "" : ",";
  for (std::size_t i = 0; i < kBoundsS.size(); ++i) {
    cumulative += buckets_[i].load();
    out += name + "_bucket{" + labels + sep + "le=\"" + Num(kBoundsS[i]) + "\"} " + std::to_string(cumulative) + "\n";
  }
  cumulative += buckets_[kBoundsS.size()].load();
  out += name + "_bucket{" + labels + sep + "le=\"+Inf\"} " + std::to_string(cumulative) + "\n";
  out += name + "_sum{" + labels + "} " + Num(static_cast<double>(sum_us_.load()) * 1e-6) + "\n";
  out += name + "_count{" + labels + "} " + std::to_string(count_.load()) + "\n";
}

void Metrics::count_request(const std::string& route, int status) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
}

LatencyHistogram& Metrics::latency(const std::string& route) {
  std::lock_guard lock(mutex_);
  auto& h = latency_[route];
  if (!h) h = std::make_unique<LatencyHistogram>();
  return *h;
}

void Metrics::gauge(const std::string& name, const std::string& help, std::function<double()> read) {
  std::lock_guard lock(mutex_);
  gauges_[name] = {help, std::move(read)};
}

std::string Metrics::exposition() {
  std::string out;
  auto counter = [&](const char* name, const char* help, std::uint64_t v) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " counter\n" + name + " " +
           std::to_string(v) + "\n";
  };
  counter("st_ingest_batches_total", "Ingest batches committed.", ingest_batches.load());
  counter("st_ingest_samples_total", "Instrument samples committed.", ingest_samples.load());
  counter("st_ingest_poses_total", "Trocar poses committed.", ingest_poses.load());
  counter("st_ingest_rejected_total", "Ingest batches refused as invalid.", ingest_rejected.load());
  counter("st_ingest_duplicates_total", "Replayed ingest batches (nothing written).", ingest_duplicates.load());
  counter("st_auth_failures_total", "Requests with a missing, unknown or revoked token.", auth_failures.load());
  std::lock_guard lock(mutex_);
  out += "# HELP st_http_requests_total HTTP requests by route and status.\n# TYPE st_http_requests_total counter\n";
  for (const auto& [key, n] : requests_)
    out += "st_http_requests_total{route=\"" + key.first + "\",status=\"" + std::to_string(key.second) + "\"} " +
           std::to_string(n) + "\n";
  out += "# HELP st_http_request_seconds Request latency by route.\n# TYPE st_http_request_seconds histogram\n";
  for (const auto& [route, h] : latency_) h->write(out, "st_http_request_seconds", "route=\"" + route + "\"");
  for (const auto& [name, g] : gauges_)
    out += "# HELP " + name + " " + g.help + "\n# TYPE " + name + " gauge\n" + name + " " + Num(g.read()) + "\n";
  return out;
}

}  // namespace st::server::api
