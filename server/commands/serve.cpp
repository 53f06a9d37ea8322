// smart-trocar serve: the HTTP/JSON service (DESIGN.md, "HTTP API", "Storage"). Configuration from an
// optional JSON file, then --db and --listen on top. SIGTERM or SIGINT shut it down cleanly: requests in
// flight finish (every acknowledged batch is committed), event streams end, the store closes.
// Camera workers and video uploads (POST /api/v1/jobs) run the vision pipeline (server/vision_bridge)
// when a vision folder is given (--vision), or always with --demo, whose simulated hospital
// (server/demo) writes its own folder beside the database.
#include <csignal>
#include <filesystem>
#include <iostream>

#include "server/api/service.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/demo/demo.h"
#include "server/demo/demo_setup.h"
#include "server/vision_bridge/vision_frame_processor.h"

namespace {

int Serve(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar serve [--config FILE] [--listen HOST:PORT] [--db FILE] [--vision DIR] "
                     "[--demo [--demo-rooms N] [--demo-trainees N] [--speed X] [--demo-fps F] [--demo-cores C]]",
                     "Serves the HTTP/JSON API, the live event streams, /healthz and /metrics. The first start on a "
                     "new database writes an admin token to admin.token beside it (mode 0600).");
  args.option("config", "FILE", "JSON settings: db, listen, max_json_bytes, max_upload_bytes, http_threads, "
                                "sse_queue, keep_alive_s, cohorts {task: cohort.json}, procedure_models {type: model.json}")
      .option("listen", "HOST:PORT", "address to listen on (default 127.0.0.1:8080)")
      .option("db", "FILE", "SQLite database file (default smart-trocar.db)")
      .option("vision", "DIR", "folder with poster.json, instruments.json and the camera files the ports' rigs name: "
                               "enables video uploads and camera workers")
      .flag("demo", "run simulated operating rooms and a skills lab through the real pipeline (rendered frames, "
                    "trackers, ingest, analytics, store); the board and /healthz say the data are simulated")
      .option("demo-rooms", "N", "demo: operating rooms", "3")
      .option("demo-trainees", "N", "demo: trainees in the skills lab (two stations)", "4")
      .option("speed", "X", "demo: operating-room session seconds per wall second", "8")
      .option("demo-fps", "F", "demo: frames per second per simulated camera (0: from the measured frame budget)", "0")
      .option("demo-cores", "C", "demo: CPU cores the simulated cameras may use (0: 60 % of the machine)", "0");
  args.parse(argv);

  st::server::config::ServiceConfig config;
  if (const auto file = args.get_optional("config")) config = st::server::config::LoadConfigFile(*file);
  if (const auto db = args.get_optional("db")) config.db_path = *db;
  if (const auto listen = args.get_optional("listen")) config.listen = *listen;
  if (const auto why = config.Check(); !why.empty()) throw st::cli::UsageError(why);
  const bool demo = args.is_set("demo");
  st::server::demo::DemoOptions demo_options;
  demo_options.rooms = static_cast<int>(args.get_int("demo-rooms"));
  demo_options.trainees = static_cast<int>(args.get_int("demo-trainees"));
  demo_options.speed = args.get_double("speed");
  demo_options.port_fps = args.get_double("demo-fps");
  demo_options.vision_cores = args.get_double("demo-cores");
  if (const auto why = demo_options.Check(); demo && !why.empty()) throw st::cli::UsageError("--demo: " + why);
  if (demo && args.get_optional("vision")) throw st::cli::UsageError("--demo brings its own vision folder; drop --vision");

  // Signals are taken by sigwait below: block them before any thread starts so none inherits them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  st::server::api::ServiceParts parts;
  st::server::demo::DemoAssets assets;
  std::shared_ptr<const st::server::vision_bridge::VisionBridge> bridge;
  if (demo) {
    config.demo = true;
    assets = st::server::demo::PrepareDemoAssets(st::server::demo::DemoVisionFolder(config.db_path));
    bridge = assets.bridge;
    std::cerr << "smart-trocar: demo: building the skills-lab cohort from simulated labelled trials\n";
    parts.analyzer = st::server::demo::DemoAnalyzer(config, demo_options);
  } else if (const auto folder = args.get_optional("vision")) {
    st::server::vision_bridge::VisionBridgeOptions options;
    options.folder = *folder;
    bridge = std::make_shared<st::server::vision_bridge::VisionBridge>(options);
  }
  if (bridge) parts.frame_processors = st::server::vision_bridge::VisionBridge::Factory(bridge);
  st::server::api::Service service(config, std::move(parts));
  if (const auto& token = service.bootstrap_token_file())
    std::cerr << "smart-trocar: new database; the admin token is in " << token->string() << " (mode 0600)\n";
  service.start();
  std::cerr << "smart-trocar: listening on " << service.base_url() << " (database " << config.db_path << ")\n";
  std::unique_ptr<st::server::demo::Demo> simulation;
  if (demo) {
    simulation = std::make_unique<st::server::demo::Demo>(service, assets.world,
                                                          st::server::vision_bridge::VisionBridge::Factory(bridge), demo_options);
    simulation->start();
    // Where to look and how to sign in; the token itself stays in its 0600 file, never on a terminal or in a log.
    const auto token_file = std::filesystem::absolute(config.db_path).parent_path() / "admin.token";
    std::cerr << "smart-trocar: demo running (simulated data): open " << service.base_url()
              << "/board.html and sign in with the token in " << token_file.string() << "\n";
  }

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  std::cerr << "smart-trocar: " << (signal_number == SIGTERM ? "SIGTERM" : "SIGINT")
            << ", finishing acknowledged work\n";
  if (simulation) simulation->stop();  // stops its running sessions through the API, which is still up
  service.shutdown();
  std::cerr << "smart-trocar: stopped\n";
  return 0;
}

const st::cli::RegisterCommand kServe("", "serve", "serve the HTTP/JSON API, the board and the demo", Serve);

}  // namespace
