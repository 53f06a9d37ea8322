// The forceps detector's training options on the command line, shared by eval forceps, eval forceps-real
// and bench forceps: --train-appearance random|toy (domain randomisation, forceps_model.h) and
// --chroma-weight W (the HOG's grey channel, instrument_channel.h).
// Thread-safety: free functions on values.
#pragma once
#include "server/cli/args.h"
#include "vision/forceps/forceps_model.h"

namespace st::cli {

// Declares the two options on args, before args.parse.
void AddForcepsTrainingOptions(Args& args);

// The training options the parsed args ask for (the rest at their defaults). Throws UsageError naming
// the option for a value outside its range.
vision::ForcepsTrainingOptions ForcepsTrainingFromArgs(const Args& args);

}  // namespace st::cli
