// smart-trocar serve: the HTTP/JSON service (DESIGN.md, "HTTP API", "Storage"). Configuration from an
// optional JSON file, then --db and --listen on top. SIGTERM or SIGINT shut it down cleanly: requests in
// flight finish (every acknowledged batch is committed), event streams end, the store closes.
#include <csignal>
#include <iostream>

#include "server/api/service.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"

namespace {

int Serve(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar serve [--config FILE] [--listen HOST:PORT] [--db FILE] [--demo]",
                     "Serves the HTTP/JSON API, the live event streams, /healthz and /metrics. The first start on a "
                     "new database writes an admin token to admin.token beside it (mode 0600).");
  args.option("config", "FILE", "JSON settings: db, listen, max_json_bytes, max_upload_bytes, http_threads, "
                                "sse_queue, keep_alive_s, cohorts {task: cohort.json}, procedure_models {type: model.json}")
      .option("listen", "HOST:PORT", "address to listen on (default 127.0.0.1:8080)")
      .option("db", "FILE", "SQLite database file (default smart-trocar.db)")
      .flag("demo", "run simulated operating rooms through the real pipeline");
  args.parse(argv);

  st::server::config::ServiceConfig config;
  if (const auto file = args.get_optional("config")) config = st::server::config::LoadConfigFile(*file);
  if (const auto db = args.get_optional("db")) config.db_path = *db;
  if (const auto listen = args.get_optional("listen")) config.listen = *listen;
  if (const auto why = config.Check(); !why.empty()) throw st::cli::UsageError(why);

  // Signals are taken by sigwait below: block them before any thread starts so none inherits them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  st::server::api::Service service(config);
  if (const auto& token = service.bootstrap_token_file())
    std::cerr << "smart-trocar: new database; the admin token is in " << token->string() << " (mode 0600)\n";
  if (args.is_set("demo"))
    std::cerr << "smart-trocar: the demo is not yet available in this build; serving without it\n";
  service.start();
  std::cerr << "smart-trocar: listening on " << service.base_url() << " (database " << config.db_path << ")\n";

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  std::cerr << "smart-trocar: " << (signal_number == SIGTERM ? "SIGTERM" : "SIGINT")
            << ", finishing acknowledged work\n";
  service.shutdown();
  std::cerr << "smart-trocar: stopped\n";
  return 0;
}

const st::cli::RegisterCommand kServe("", "serve", "serve the HTTP/JSON API, the board and the demo", Serve);

}  // namespace
