#include "server/io/jigsaws.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace st::server {

namespace {

std::string Where(const std::string& source, long long line) { return source + ":" + std::to_string(line) + ": "; }

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream s(line);
  std::string tok;
  while (s >> tok) out.push_back(tok);
  return out;
}

// The first column (0-based) of each patient-side arm and the arm's name.
constexpr int kPsmFirstColumn[2] = {38, 57};
constexpr const char* kPsmName[2] = {"PSM1", "PSM2"};

}  // namespace

std::vector<analytics::InstrumentTrack> ReadJigsawsKinematics(std::istream& in, const std::string& source) {
  std::vector<analytics::InstrumentTrack> tracks(2);
  for (int a = 0; a < 2; ++a) tracks[static_cast<std::size_t>(a)].port = tracks[static_cast<std::size_t>(a)].code = kPsmName[a];
  std::string line;
  long long line_no = 0, frame = 0;
  double values[76];
  while (std::getline(in, line)) {
    ++line_no;
    const char* p = line.data();
    const char* end = p + line.size();
    int count = 0;
    while (true) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p >= end) break;
      const char* tok_end = p;
      while (tok_end < end && !std::isspace(static_cast<unsigned char>(*tok_end))) ++tok_end;
      if (count >= 76) throw std::invalid_argument(Where(source, line_no) + "expected 76 columns, found more");
      double v = 0;
      const auto [ptr, ec] = std::from_chars(p, tok_end, v);
      if (ec != std::errc() || ptr != tok_end)
        throw std::invalid_argument(Where(source, line_no) + "column " + std::to_string(count + 1) + " is not a number: '" +
                                    std::string(p, tok_end) + "'");
      if (!std::isfinite(v))
        throw std::invalid_argument(Where(source, line_no) + "column " + std::to_string(count + 1) + " is not finite");
      values[count++] = v;
      p = tok_end;
    }
    if (count == 0) continue;  // blank line
    if (count != 76)
      throw std::invalid_argument(Where(source, line_no) + "expected 76 columns, found " + std::to_string(count));
    const auto t_us = static_cast<std::int64_t>(std::llround(static_cast<double>(frame) * 1e6 / kJigsawsRateHz));
    for (int a = 0; a < 2; ++a) {
      const double* v = values + kPsmFirstColumn[a];
      const Eigen::Vector3d tip_mm(v[0] * 1000, v[1] * 1000, v[2] * 1000);
      Eigen::Vector3d axis(v[5], v[8], v[11]);  // r13, r23, r33
      axis = axis.norm() > 1e-9 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::Constant(analytics::InstrumentSample::kUnknown);
      tracks[static_cast<std::size_t>(a)].push(t_us, tip_mm, analytics::InstrumentSample::kUnknown, v[18], axis);
    }
    ++frame;
  }
  if (frame == 0) throw std::invalid_argument(source + ": empty file, expected JIGSAWS kinematics (76 columns per line)");
  return tracks;
}

std::vector<analytics::InstrumentTrack> ReadJigsawsKinematics(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadJigsawsKinematics(in, path.string());
}

std::vector<JigsawsMetaRow> ReadJigsawsMeta(std::istream& in, const std::string& source) {
  std::vector<JigsawsMetaRow> rows;
  std::string line;
  long long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto f = SplitWhitespace(line);
    if (f.empty()) continue;
    if (f.size() < 3) throw std::invalid_argument(Where(source, line_no) + "expected trial, level and GRS, found " + std::to_string(f.size()) + " fields");
    JigsawsMetaRow row;
    row.trial = f[0];
    row.level = f[1];
    if (row.level != "N" && row.level != "I" && row.level != "E")
      throw std::invalid_argument(Where(source, line_no) + "level must be N, I or E, got '" + row.level + "'");
    auto integer = [&](const std::string& s, const char* what) {
      int v = 0;
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || ptr != s.data() + s.size())
        throw std::invalid_argument(Where(source, line_no) + what + " is not an integer: '" + s + "'");
      return v;
    };
    row.grs_total = integer(f[2], "GRS total");
    for (std::size_t i = 3; i < f.size(); ++i) row.grs_items.push_back(integer(f[i], "GRS item"));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw std::invalid_argument(source + ": empty meta file");
  return rows;
}

std::vector<JigsawsMetaRow> ReadJigsawsMeta(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadJigsawsMeta(in, path.string());
}

std::optional<JigsawsTrialName> ParseJigsawsTrialName(const std::string& trial) {
  const auto us = trial.rfind('_');
  if (us == std::string::npos || us == 0 || trial.size() - us != 5) return std::nullopt;
  const std::string tail = trial.substr(us + 1);  // "B001"
  if (!std::isalpha(static_cast<unsigned char>(tail[0]))) return std::nullopt;
  for (std::size_t i = 1; i < 4; ++i)
    if (!std::isdigit(static_cast<unsigned char>(tail[i]))) return std::nullopt;
  JigsawsTrialName n;
  n.task = trial.substr(0, us);
  n.user = tail.substr(0, 1);
  n.supertrial = std::stoi(tail.substr(1));
  return n;
}

}  // namespace st::server
