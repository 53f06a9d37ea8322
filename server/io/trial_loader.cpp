#include "server/io/trial_loader.h"

#include <fstream>
#include <stdexcept>

#include "server/io/jigsaws.h"
#include "server/io/tool_csv.h"

namespace st::server {

TrialFormat ParseTrialFormat(const std::string& name) {
  if (name == "auto") return TrialFormat::kAuto;
  if (name == "tool-csv") return TrialFormat::kToolCsv;
  if (name == "jigsaws") return TrialFormat::kJigsaws;
  throw std::invalid_argument("format must be auto, tool-csv or jigsaws, got '" + name + "'");
}

std::vector<analytics::InstrumentTrack> LoadTrialTracks(const std::filesystem::path& path, TrialFormat format) {
  if (format == TrialFormat::kAuto) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
    std::string line;
    while (std::getline(in, line) && line.find_first_not_of(" \t\r") == std::string::npos) {
    }
    format = line.rfind("frame,", 0) == 0 ? TrialFormat::kToolCsv : TrialFormat::kJigsaws;
  }
  if (format == TrialFormat::kJigsaws) return ReadJigsawsKinematics(path);
  std::vector<analytics::InstrumentSample> samples;
  for (auto& row : ReadToolCsv(path)) samples.push_back(std::move(row.sample));
  return analytics::TracksFromSamples(samples);
}

}  // namespace st::server
