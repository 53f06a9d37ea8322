// smart-trocar eval trocar: the trocar issue's figures on rendered standard conditions: ten 300-frame
// trajectories in tracking mode, the two-crosses-visible obstruction condition, and the markerless mode's
// rotation drift over 60 s sequences of pivoting.
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/eval/markerless_harness.h"
#include "server/eval/trocar_harness.h"

namespace {

int EvalTrocar(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval trocar [--trajectories N] [--frames N] [--markerless-sequences N] [--seed S]",
                     "Pose accuracy of the cross pipeline under the standard conditions (tracking mode, with the ArUco\n"
                     "baseline), with all but two crosses of every frame obstructed, and the markerless mode's rotation\n"
                     "drift over 60 s of pivoting at 30 Hz.");
  args.option("trajectories", "N", "trajectories", "10").option("frames", "N", "frames per trajectory", "300")
      .option("markerless-sequences", "N", "60 s markerless sequences (0: skip)", "3")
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
  if (const auto sequences = args.get_int("markerless-sequences"); sequences > 0) {
    st::server::MarkerlessHarnessOptions markerless;
    markerless.sequences = static_cast<int>(sequences);
    markerless.seed = o.seed;
    out["markerless"] = st::server::RunMarkerlessHarness(markerless);
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalTrocar("eval", "trocar", "trocar pose accuracy on rendered standard conditions", EvalTrocar);

}  // namespace
