// smart-trocar bench trocar: the cross pipeline against OpenCV's ArUco pipeline on the same rendered
// frames of the same printed area, single thread, accuracy and per-frame time as JSON.
#include <iostream>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/eval/trocar_harness.h"

namespace {

int BenchTrocar(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench trocar [--trajectories N] [--frames N] [--seed S] [--full-detection]",
                     "Renders standard-condition trajectories and tracks them with the cross poster and with an ArUco\n"
                     "grid board of the same area; prints both pipelines' accuracy and thread CPU time per frame.");
  args.option("trajectories", "N", "trajectories", "3").option("frames", "N", "frames per trajectory", "100")
      .option("seed", "S", "random seed", "1").flag("full-detection", "cross pipeline without tracking mode");
  args.parse(argv);
  st::server::TrocarHarnessOptions o;
  o.trajectories = static_cast<int>(args.get_int("trajectories"));
  o.frames = static_cast<int>(args.get_int("frames"));
  o.seed = static_cast<std::uint64_t>(args.get_int("seed"));
  o.tracking_mode = !args.is_set("full-detection");
  std::cout << st::server::RunTrocarHarness(o).ToJson().dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchTrocar("bench", "trocar", "cross poster vs ArUco board: accuracy and time per frame",
                                            BenchTrocar);

}  // namespace
