#include "server/api/service.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "server/analysis/engine_analyzer.h"
#include "server/api/static_files.h"
#include "server/io/cohort_json.h"
#include "server/io/procedure_model_io.h"

namespace st::server::api {

Service::Service(config::ServiceConfig config, ServiceParts parts)
    : config_(std::move(config)), hub_(static_cast<std::size_t>(config_.sse_queue)) {
  if (const auto why = config_.Check(); !why.empty()) throw std::invalid_argument("configuration: " + why);
  if (config_.db_path != ":memory:" && !std::filesystem::exists(config_.db_path)) {
    // Created readable by its owner only before SQLite opens it; the -wal and -shm files inherit the mode.
    const int fd = ::open(config_.db_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) throw std::runtime_error("cannot create database " + config_.db_path + ": " + std::strerror(errno));
    ::close(fd);
  }
  store_ = store::OpenSqliteStore(config_.db_path);
  if (parts.analyzer) {
    analyzer_ = std::move(parts.analyzer);
  } else {
    analysis::EngineAnalyzerOptions engine;
    for (const auto& [task, file] : config_.cohort_files) engine.cohorts[task] = LoadCohort(file);
    for (const auto& [type, file] : config_.procedure_model_files) engine.procedure_models[type] = ReadProcedureModel(file);
    analyzer_ = std::make_unique<analysis::EngineSessionAnalyzer>(std::move(engine));
  }
  auth_ = std::make_unique<auth::TokenAuthenticator>(*store_);
  std::optional<std::filesystem::path> token_file = parts.token_file;
  const bool memory = config_.db_path == ":memory:";
  if (!token_file && !memory) token_file = std::filesystem::absolute(config_.db_path).parent_path() / "admin.token";
  if (token_file) bootstrap_file_ = auth::EnsureBootstrapAdmin(*store_, std::filesystem::weakly_canonical(*token_file));
  pipeline_ = std::make_unique<ingest::IngestPipeline>(*store_, *analyzer_, hub_, metrics_);
  const auto upload_dir = memory ? std::filesystem::temp_directory_path() / "smart-trocar-uploads"
                                 : std::filesystem::absolute(config_.db_path).parent_path() / "uploads";
  jobs_ = std::make_unique<ingest::JobRunner>(*store_, *pipeline_, parts.frame_processors, upload_dir);
  context_ = std::unique_ptr<ServiceContext>(new ServiceContext{*store_, *pipeline_, *auth_, hub_, metrics_, jobs_.get(),
                                                                [this] { return stopping_.load(); }, config_.demo});
  RouterOptions router_options;
  router_options.max_json_bytes = config_.max_json_bytes;
  router_options.auth_limits.max_failures = config_.auth_max_failures;
  router_options.auth_limits.window_s = config_.auth_window_s;
  router_options.auth_limits.lockout_s = config_.auth_lockout_s;
  router_ = std::make_unique<Router>(ApiRoutes(*context_), *auth_, *store_, metrics_, router_options);
  if (const auto web = FindWebRoot(config_.web_root)) static_files_ = std::make_unique<StaticFiles>(*web);

  metrics_.gauge("st_event_stream_clients", "Connected Server-Sent-Event clients.",
                 [this] { return static_cast<double>(hub_.subscribers()); });
  metrics_.gauge("st_event_stream_dropped", "Event-stream messages dropped for slow clients.",
                 [this] { return static_cast<double>(hub_.dropped()); });
  metrics_.gauge("st_camera_queue_depth", "Frames queued in all camera workers.", [this] {
    std::lock_guard lock(workers_mutex_);
    double n = 0;
    for (const auto& w : workers_) n += static_cast<double>(w->stats().queue_depth);
    return n;
  });
  metrics_.gauge("st_camera_frames_processed", "Frames processed by camera workers.", [this] {
    std::lock_guard lock(workers_mutex_);
    double n = 0;
    for (const auto& w : workers_) n += static_cast<double>(w->stats().frames_processed);
    return n;
  });
  metrics_.gauge("st_camera_frames_dropped", "Frames dropped by camera workers' full queues.", [this] {
    std::lock_guard lock(workers_mutex_);
    double n = 0;
    for (const auto& w : workers_) n += static_cast<double>(w->stats().frames_dropped);
    return n;
  });
}

Service::~Service() { shutdown(); }

std::string Service::base_url() const {
  return std::string(config_.tls() ? "https://" : "http://") + config::ParseListen(config_.listen).host + ":" + std::to_string(port_);
}

void Service::start() {
  const auto address = config::ParseListen(config_.listen);
  if (config_.tls()) {
    // Debian's cpp-httplib is built with CPPHTTPLIB_OPENSSL_SUPPORT against the system OpenSSL.
    for (const auto& f : {config_.tls_cert, config_.tls_key})
      if (!std::filesystem::is_regular_file(f)) throw std::runtime_error("TLS file " + f + " is not readable");
    auto tls = std::make_unique<httplib::SSLServer>(config_.tls_cert.c_str(), config_.tls_key.c_str());
    if (!tls->is_valid())
      throw std::runtime_error("cannot use TLS certificate " + config_.tls_cert + " with key " + config_.tls_key +
                               " (not PEM, or the key does not match)");
    http_ = std::move(tls);
  } else {
    http_ = std::make_unique<httplib::Server>();
  }
  const int threads = config_.http_threads;
  http_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  http_->set_payload_max_length(config_.max_upload_bytes);
  http_->set_keep_alive_timeout(config_.keep_alive_s);
  http_->set_keep_alive_max_count(100000);
  // Small JSON replies must not wait for the peer's delayed ACK (Nagle): that alone costs ~40 ms a reply.
  http_->set_tcp_nodelay(true);
  router_->mount(*http_);
  if (static_files_) static_files_->mount(*http_);  // after the API: its routes take precedence
  if (address.port == 0) {
    port_ = http_->bind_to_any_port(address.host.c_str());
    if (port_ <= 0) throw std::runtime_error("cannot listen on " + address.host + ":0");
  } else {
    if (!http_->bind_to_port(address.host.c_str(), address.port))
      throw std::runtime_error("cannot listen on " + config_.listen);
    port_ = address.port;
  }
  http_thread_ = std::thread([this] { http_->listen_after_bind(); });
}

void Service::attach_camera(store::Id session_id, const std::string& port, std::unique_ptr<ingest::FrameSource> source,
                            std::unique_ptr<ingest::FrameProcessor> processor, ingest::CameraWorkerOptions options) {
  auto* pipeline = pipeline_.get();
  auto worker = std::make_unique<ingest::CameraWorker>(
      session_id, port, std::move(source), std::move(processor),
      [pipeline](store::IngestBatch b) { pipeline->ingest(b); }, options);
  // Source faults are marked in the session's timeline as gap / gap_end events.
  worker->set_event_sink([store = store_.get()](store::Event e) { store->add_events({e}); });
  worker->start();
  std::lock_guard lock(workers_mutex_);
  // Workers whose finite source ended have committed everything: release them (threads joined, processor
  // freed), so that a service running camera sessions one after another keeps only the live ones.
  std::erase_if(workers_, [](const auto& w) {
    if (!w->stats().finished) return false;
    w->wait();
    return true;
  });
  workers_.push_back(std::move(worker));
}

void Service::shutdown() {
  if (stopped_) return;
  stopped_ = true;
  stopping_ = true;
  hub_.close();  // event streams end, so that their threads are free to stop
  if (http_) {
    http_->stop();  // no new connections; requests in flight run to their (committed) reply
    if (http_thread_.joinable()) http_thread_.join();
  }
  {
    std::lock_guard lock(workers_mutex_);
    for (auto& w : workers_) w->stop();  // commits the last partial batch of each camera
  }
  if (jobs_) jobs_->wait_all();
  // The store's destructor drains the writer queue before closing the database.
}

}  // namespace st::server::api
