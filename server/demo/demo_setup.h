// What `serve --demo` (and the demo's test) put together before the service starts: the world's files
// written to a vision folder and the vision bridge loaded back from it (the service's FrameProcessor
// factory), and an analyzer that knows the demo's cohort besides the configured ones.
// Thread-safety: free functions.
#pragma once
#include <filesystem>
#include <memory>

#include "server/analysis/session_analyzer.h"
#include "server/config/config.h"
#include "server/demo/demo.h"
#include "server/demo/demo_world.h"
#include "server/vision_bridge/vision_frame_processor.h"

namespace st::server::demo {

struct DemoAssets {
  std::shared_ptr<const DemoWorld> world;
  std::shared_ptr<const vision_bridge::VisionBridge> bridge;
};

// The folder beside the database where the demo keeps its poster, camera and catalog files.
std::filesystem::path DemoVisionFolder(const std::string& db_path);

DemoAssets PrepareDemoAssets(const std::filesystem::path& folder, std::uint64_t seed = 1);

// The analytics engine with the configuration's cohorts and procedure models, plus the skills lab's
// cohort built now (demo_cohort.h) at the lab's sample rate and session length.
std::unique_ptr<analysis::SessionAnalyzer> DemoAnalyzer(const config::ServiceConfig& config, const DemoOptions& options);

}  // namespace st::server::demo
