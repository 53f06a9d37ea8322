#include "server/commands/forceps_training_args.h"

namespace st::cli {

void AddForcepsTrainingOptions(Args& args) {
  args.option("train-appearance", "T", "training instruments: random (domain randomisation, forceps_model.h), or toy", "random")
      .option("chroma-weight", "W", "share of R - G in the HOG's grey channel, 0..1 (instrument_channel.h)", "0.5");
}

vision::ForcepsTrainingOptions ForcepsTrainingFromArgs(const Args& args) {
  const std::string appearance = args.get("train-appearance");
  if (appearance != "toy" && appearance != "random") throw UsageError("--train-appearance must be toy or random");
  vision::ForcepsTrainingOptions training;
  training.randomise_instrument = appearance == "random";
  training.channel.chroma_weight = args.get_double("chroma-weight");
  if (!(training.channel.chroma_weight >= 0 && training.channel.chroma_weight <= 1)) throw UsageError("--chroma-weight must be in [0, 1]");
  return training;
}

}  // namespace st::cli
