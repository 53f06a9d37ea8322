#include "server/io/phase_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "server/io/anvil.h"
#include "server/io/csv.h"

namespace st::server {

std::optional<double> ParseFrameTimestamp(const std::string& text, double fps, const std::string& where) {
  if (text.empty() || text == "NA") return std::nullopt;
  int part[4] = {0, 0, 0, 0};
  std::size_t field = 0, digits = 0;
  for (char c : text) {
    if (c == ':') {
      if (digits == 0 || ++field > 3) field = 9;
      digits = 0;
    } else if (c >= '0' && c <= '9' && field < 4 && digits < 6) {
      part[field] = part[field] * 10 + (c - '0');
      ++digits;
    } else {
      field = 9;
    }
    if (field > 3) break;
  }
  if (field != 3 || digits == 0 || part[1] >= 60 || part[2] >= 60 || part[3] >= fps)
    throw std::invalid_argument(where + ": not a HH:MM:SS:FF time at " + std::to_string(static_cast<int>(fps)) +
                                " fps: '" + text + "'");
  return part[0] * 3600.0 + part[1] * 60.0 + part[2] + part[3] / fps;
}

namespace {

std::vector<std::string> ReadLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open " + path.string());
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool IsPhaseTableHeader(const CsvLine& header) {
  if (header.size() < 3 || header.text(0) != "ID") return false;
  for (std::size_t i = 1; i < header.size(); ++i) {
    const auto& h = header.text(i);
    if (h.size() > 2 && h.substr(h.size() - 2) == "-S") return true;
  }
  return false;
}

std::string TrimRight(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

}  // namespace

std::vector<std::pair<std::string, analytics::PhaseAnnotation>> ReadPhaseTable(const std::filesystem::path& path,
                                                                             double fps) {
  const auto lines = ReadLines(path);
  const std::string source = path.string();
  if (lines.empty()) throw std::invalid_argument(source + ": empty file");
  const CsvLine header(lines[0], source, 1);
  if (!IsPhaseTableHeader(header))
    throw std::invalid_argument(source + ":1: not a phase table (needs column ID then <phase>-S/-E columns)");
  struct Columns {
    std::string phase;
    std::size_t start = 0, end = 0;
  };
  std::vector<Columns> phases;
  for (std::size_t i = 1; i < header.size(); ++i) {
    const auto& h = header.text(i);
    if (h.size() <= 2 || h.substr(h.size() - 2) != "-S") continue;
    const std::string phase = TrimRight(h.substr(0, h.size() - 2));
    std::size_t end_col = 0;
    for (std::size_t j = 1; j < header.size(); ++j)
      if (header.text(j).size() > 2 && TrimRight(header.text(j).substr(0, header.text(j).size() - 2)) == phase &&
          header.text(j).substr(header.text(j).size() - 2) == "-E")
        end_col = j;
    if (end_col == 0) throw std::invalid_argument(source + ":1: phase '" + phase + "' has -S but no -E column");
    phases.push_back({phase, i, end_col});
  }
  std::vector<std::pair<std::string, analytics::PhaseAnnotation>> out;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    if (lines[n].find_first_not_of(" \t\r,") == std::string::npos) continue;
    const CsvLine row(lines[n], source, static_cast<long long>(n + 1));
    row.expect_columns(header.size());
    const std::string id = row.text(0);
    if (id.empty()) row.fail(0, "ID", "is empty");
    analytics::PhaseAnnotation ann;
    ann.annotator = source + ":" + std::to_string(n + 1);
    for (const auto& c : phases) {
      const std::string where = source + ":" + std::to_string(n + 1) + ": " + c.phase;
      const auto s = ParseFrameTimestamp(row.text(c.start), fps, where + "-S");
      const auto e = ParseFrameTimestamp(row.text(c.end), fps, where + "-E");
      if (s.has_value() != e.has_value())
        throw std::invalid_argument(where + ": start and end must both be given or both be NA");
      if (!s) continue;
      if (*e < *s) throw std::invalid_argument(where + ": ends before it starts");
      ann.segments.push_back({c.phase, *s, *e});
      ann.end_s = std::max(ann.end_s, *e);
    }
    if (ann.segments.empty()) throw std::invalid_argument(source + ":" + std::to_string(n + 1) + ": no phase given");
    out.emplace_back(id, std::move(ann));
  }
  if (out.empty()) throw std::invalid_argument(source + ": no rows");
  return out;
}

std::map<std::string, double> ReadVideoLengths(const std::filesystem::path& path, double fps) {
  const auto lines = ReadLines(path);
  const std::string source = path.string();
  if (lines.empty()) throw std::invalid_argument(source + ": empty file");
  const CsvLine header(lines[0], source, 1);
  std::size_t col = 0;
  for (std::size_t i = 1; i < header.size(); ++i)
    if (header.text(i) == "video_len") col = i;
  if (col == 0) throw std::invalid_argument(source + ":1: no video_len column");
  std::map<std::string, double> out;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    if (lines[n].find_first_not_of(" \t\r,") == std::string::npos) continue;
    const CsvLine row(lines[n], source, static_cast<long long>(n + 1));
    const double frames = row.number(col, "video_len");
    if (!(frames > 0)) row.fail(col, "video_len", "must be positive");
    out[row.text(0)] = frames / fps;
  }
  return out;
}

std::vector<analytics::AnnotatedProcedure> LoadPhaseData(const std::filesystem::path& dir,
                                                         const std::map<std::string, double>* lengths_s) {
  if (!std::filesystem::is_directory(dir)) throw std::invalid_argument(dir.string() + " is not a folder");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, analytics::AnnotatedProcedure> by_id;
  for (const auto& f : files) {
    const std::string ext = f.extension().string();
    if (ext == ".anvil") {
      auto [id, ann] = ReadAnvil(f);
      by_id[id].annotations.push_back(std::move(ann));
    } else if (ext == ".csv") {
      const auto lines = ReadLines(f);
      if (lines.empty() || !IsPhaseTableHeader(CsvLine(lines[0], f.string(), 1))) continue;  // lengths, factors
      for (auto& [id, ann] : ReadPhaseTable(f)) by_id[id].annotations.push_back(std::move(ann));
    }
  }
  if (by_id.empty()) throw std::invalid_argument(dir.string() + " holds no phase table (*.csv) or ANVIL file (*.anvil)");
  std::vector<analytics::AnnotatedProcedure> out;
  for (auto& [id, proc] : by_id) {
    proc.id = id;
    if (lengths_s != nullptr) {
      const auto it = lengths_s->find(id);
      if (it == lengths_s->end()) throw std::invalid_argument("the lengths file has no video '" + id + "'");
      for (auto& ann : proc.annotations) {
        if (it->second + 0.5 < ann.end_s)
          throw std::invalid_argument("video '" + id + "' is " + std::to_string(it->second) +
                                      " s long but its annotation runs to " + std::to_string(ann.end_s) + " s");
        ann.end_s = std::max(it->second, ann.end_s);
      }
    }
    out.push_back(std::move(proc));
  }
  return out;
}

}  // namespace st::server
