// `smart-trocar calibrate --pivot`: calibrate.cpp hands its arguments here when --pivot is among them.
// Thread-safety: a command entry point, run on the main thread.
#pragma once
#include <string>
#include <vector>

namespace st::cli {

int CalibratePivot(const std::vector<std::string>& argv);

}  // namespace st::cli
