// The service's configuration: a JSON file (every key optional, unknown keys refused) and command-line
// overrides on top (--db, --listen). Defaults match DESIGN.md: 127.0.0.1:8080.
// Thread-safety: plain values and pure functions.
#pragma once
#include <filesystem>
#include <map>
#include <string>

namespace st::server::config {

struct ServiceConfig {
  // SQLite database file; the bootstrap admin token goes to admin.token beside it.
  std::string db_path = "smart-trocar.db";
  // HOST:PORT to listen on; port 0 picks a free port (tests).
  std::string listen = "127.0.0.1:8080";
  // Largest JSON body, bytes. 8 MiB holds an ingest batch of 20000 samples (~4 MB) with room to spare.
  std::size_t max_json_bytes = 8u << 20;
  // Largest body of any request (video uploads), bytes.
  std::size_t max_upload_bytes = 512u << 20;
  // HTTP worker threads: each keep-alive client and each event stream holds one. 128 serves 50 readers,
  // 64 rooms' devices and a few dozen board streams.
  int http_threads = 128;
  // Messages queued per event-stream client before its oldest are dropped.
  int sse_queue = 256;
  // Seconds an idle keep-alive connection is kept.
  int keep_alive_s = 5;
  // Skill cohorts by training task (cohort.json of `smart-trocar cohort build`): sessions of these tasks
  // are scored against them.
  std::map<std::string, std::string> cohort_files;
  // Procedure models by procedure type name (server/io/procedure_model_io.h); others use the built-in.
  std::map<std::string, std::string> procedure_model_files;
  // The data are simulated (`serve --demo`): /healthz and the board say so, so that every page can.
  bool demo = false;
  // Directory of the web pages (web/ of the source tree). Empty: the source tree's web/ for a build run
  // from its tree, else <executable>/../share/smart-trocar/web; no pages are served when neither exists.
  std::string web_root;
  // HTTPS through OpenSSL: PEM certificate (chain) and private key files. Both or neither; with neither
  // the service speaks plain HTTP (loopback, or behind a TLS-terminating proxy).
  std::string tls_cert;
  std::string tls_key;
  // Failed authentications per client address within auth_window_s before the address gets 429 for
  // auth_lockout_s (server/auth/rate_limiter.h).
  int auth_max_failures = 10;
  int auth_window_s = 60;
  int auth_lockout_s = 60;
  bool tls() const { return !tls_cert.empty(); }
  std::string Check() const;
};

// Reads a JSON config file over the defaults; throws std::runtime_error naming the file and key.
ServiceConfig LoadConfigFile(const std::filesystem::path& file);

struct ListenAddress {
  std::string host;
  int port = 0;
};
// "HOST:PORT" -> parts; throws std::invalid_argument for anything else.
ListenAddress ParseListen(const std::string& listen);

}  // namespace st::server::config
