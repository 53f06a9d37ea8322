// smart-trocar serve: the HTTP service. The service issue fills storage, ingest and the API; this entry
// serves /healthz so that deployment and the README's run command can be checked from day one.
#include <httplib.h>

#include <csignal>
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"

namespace {

httplib::Server* g_server = nullptr;

int Serve(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar serve [--listen HOST:PORT] [--db FILE] [--demo]",
                     "Serves the HTTP/JSON API and the web board.");
  args.option("listen", "HOST:PORT", "address to listen on", "127.0.0.1:8080")
      .option("db", "FILE", "SQLite database file", "smart-trocar.db")
      .flag("demo", "run simulated operating rooms through the real pipeline");
  args.parse(argv);
  const std::string listen = args.get("listen");
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) throw st::cli::UsageError("--listen must be HOST:PORT, got '" + listen + "'");
  const std::string host = listen.substr(0, colon);
  int port = 0;
  try {
    port = std::stoi(listen.substr(colon + 1));
  } catch (const std::exception&) {
    throw st::cli::UsageError("--listen port must be a number, got '" + listen.substr(colon + 1) + "'");
  }
  httplib::Server server;
  server.Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"status\": \"ok\"}", "application/json");
  });
  g_server = &server;
  std::signal(SIGTERM, [](int) { if (g_server) g_server->stop(); });
  std::signal(SIGINT, [](int) { if (g_server) g_server->stop(); });
  std::cerr << "smart-trocar: listening on http://" << host << ":" << port << "\n";
  if (!server.listen(host.c_str(), port)) throw std::runtime_error("cannot listen on " + listen);
  return 0;
}

const st::cli::RegisterCommand kServe("", "serve", "serve the HTTP/JSON API, the board and the demo", Serve);

}  // namespace
