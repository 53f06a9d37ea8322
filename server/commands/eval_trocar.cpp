// smart-trocar eval trocar: the trocar issue's figures on rendered standard conditions: ten 300-frame
// trajectories in tracking mode, and the two-crosses-visible obstruction condition.
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/eval/trocar_harness.h"

namespace {

int EvalTrocar(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval trocar [--trajectories N] [--frames N] [--seed S]",
                     "Pose accuracy of the cross pipeline under the standard conditions (tracking mode, with the ArUco\n"
                     "baseline), and with all but two crosses of every frame obstructed.");
  args.option("trajectories", "N", "trajectories", "10").option("frames", "N", "frames per trajectory", "300")
      .option("seed", "S", "random seed", "1");
  args.parse(argv);
  st::server::TrocarHarnessOptions o;
  o.trajectories = static_cast<int>(args.get_int("trajectories"));
  o.frames = static_cast<int>(args.get_int("frames"));
  o.seed = static_cast<std::uint64_t>(args.get_int("seed"));
  nlohmann::json out;
  out["standard"] = st::server::RunTrocarHarness(o).ToJson();
  st::server::TrocarHarnessOptions obstructed = o;
  obstructed.aruco = false;
  obstructed.obstruct_all_but_two = true;
  obstructed.trajectories = std::max(1, o.trajectories / 5);
  out["two_crosses_visible"] = st::server::RunTrocarHarness(obstructed).ToJson();
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalTrocar("eval", "trocar", "trocar pose accuracy on rendered standard conditions", EvalTrocar);

}  // namespace
