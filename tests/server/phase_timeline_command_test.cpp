// `smart-trocar timeline` end to end on a simulated cholecystectomy written as a tool CSV.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analytics/timeline/cholecystectomy_simulator.h"
#include "server/io/procedure_model_io.h"
#include "server/io/tool_csv.h"
#include "support.h"

namespace fs = std::filesystem;
namespace an = st::analytics;

TEST_CASE("smart-trocar timeline turns a tool CSV into events, phases, predictions and alerts", "[phase][command]") {
  const fs::path exe = st::testing::binary_dir() / "smart-trocar";
  ST_SKIP_WITHOUT(exe);
  const fs::path dir = fs::temp_directory_path() / "st_timeline_command_test";
  fs::create_directories(dir);
  const auto model = st::server::DefaultCholecystectomyModel();
  an::SimulationOptions sim;
  sim.fps = 2;
  const auto proc = an::SimulateCholecystectomy(model, 3, sim);
  {
    std::ofstream csv(dir / "tools.csv");
    st::server::WriteToolCsvHeader(csv);
    long long frame = 0;
    for (auto s : an::RenderSamples(proc, 3, sim)) {
      s.type.clear();  // the CSV has no type column: the command maps instrument names to types
      st::server::WriteToolCsvRow(csv, {frame++, s});
    }
  }
  const std::string cmd = exe.string() + " timeline --tools " + (dir / "tools.csv").string() + " --out " +
                          (dir / "events.json").string() + " 2>" + (dir / "stderr.txt").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(dir / "events.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["procedure"] == "laparoscopic_cholecystectomy");
  REQUIRE(j["events"].size() > 10);
  CHECK(j["events"][0]["kind"] == "procedure_start");
  CHECK(j["events"].back()["kind"] == "procedure_end");
  std::vector<std::string> phases;
  for (const auto& p : j["phases"]) phases.push_back(p["phase"]);
  REQUIRE(phases.size() >= 5);
  CHECK(phases.front() == "Preparation");
  for (std::size_t i = 1; i < phases.size(); ++i)  // recognised in the expected order
    CHECK(model.PhaseIndex(phases[i]) > model.PhaseIndex(phases[i - 1]));
  CHECK(static_cast<long long>(j["predictions"].size()) > proc.end_us / 60000000);  // at least one a minute
  const double end_s = proc.end_us / 1e6;
  const auto& last = j["predictions"].back();
  CHECK(std::abs(last["predicted_end_t_s"].get<double>() - end_s) < 600);
  bool started = false;
  for (const auto& a : j["alerts"]) started |= a["rule"] == "procedure_started";
  CHECK(started);
  // Bad input: one clear line, non-zero exit.
  std::ofstream(dir / "bad.csv") << "frame,t_s\n1,2\n";
  const std::string bad = exe.string() + " timeline --tools " + (dir / "bad.csv").string() + " --out " +
                          (dir / "x.json").string() + " 2>/dev/null";
  CHECK(std::system(bad.c_str()) != 0);
}
