#include "server/demo/demo_setup.h"

#include <unistd.h>

#include "server/analysis/engine_analyzer.h"
#include "server/demo/demo_cohort.h"
#include "server/io/cohort_json.h"
#include "server/io/procedure_model_io.h"

namespace st::server::demo {

std::filesystem::path DemoVisionFolder(const std::string& db_path) {
  if (db_path == ":memory:") return std::filesystem::temp_directory_path() / ("smart-trocar-demo-" + std::to_string(::getpid()));
  return std::filesystem::absolute(db_path).parent_path() / "demo-vision";
}

DemoAssets PrepareDemoAssets(const std::filesystem::path& folder, std::uint64_t seed) {
  DemoAssets assets;
  auto world = std::make_shared<DemoWorld>(folder, seed);
  vision_bridge::VisionBridgeOptions options;
  options.folder = folder;
  assets.bridge = std::make_shared<vision_bridge::VisionBridge>(options);
  assets.world = std::move(world);
  return assets;
}

std::unique_ptr<analysis::SessionAnalyzer> DemoAnalyzer(const config::ServiceConfig& config, const DemoOptions& options) {
  analysis::EngineAnalyzerOptions engine;
  for (const auto& [task, file] : config.cohort_files) engine.cohorts[task] = LoadCohort(file);
  for (const auto& [type, file] : config.procedure_model_files) engine.procedure_models[type] = ReadProcedureModel(file);
  DemoCohortOptions cohort;
  cohort.transfers = options.transfers;
  cohort.rate_hz = options.lab_rate_hz;
  cohort.seed = options.seed;
  if (!engine.cohorts.count(kDemoTask)) engine.cohorts[kDemoTask] = BuildDemoCohort(cohort);
  return std::make_unique<analysis::EngineSessionAnalyzer>(std::move(engine));
}

}  // namespace st::server::demo
