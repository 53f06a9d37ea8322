#include "server/io/lap_annotations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace st::server {
namespace {

// The text between <tag> and </tag> starting the search at pos; npos when there is no further <tag>.
bool NextElement(const std::string& text, const std::string& tag, size_t& pos, std::string& inner,
                 const std::string& source) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const size_t start = text.find(open, pos);
  if (start == std::string::npos) return false;
  const size_t end = text.find(close, start + open.size());
  if (end == std::string::npos) {
    throw std::invalid_argument(source + ": <" + tag + "> at byte " + std::to_string(start) + " is not closed");
  }
  inner = text.substr(start + open.size(), end - start - open.size());
  pos = end + close.size();
  return true;
}

}  // namespace

LapAnnotations ParseLapAnnotations(const std::string& xml, const std::string& source) {
  LapAnnotations out;
  size_t pos = 0;
  std::string frame;
  while (NextElement(xml, "frame", pos, frame, source)) {
    size_t fpos = 0;
    std::string index_text;
    if (!NextElement(frame, "PositionIndex", fpos, index_text, source)) {
      throw std::invalid_argument(source + ": a <frame> before byte " + std::to_string(pos) + " has no <PositionIndex>");
    }
    long long index = 0;
    {
      std::istringstream in(index_text);
      std::string rest;
      if (!(in >> index) || (in >> rest)) {
        throw std::invalid_argument(source + ": <PositionIndex> '" + index_text + "' is not a frame number");
      }
    }
    if (out.count(index)) throw std::invalid_argument(source + ": frame " + std::to_string(index) + " appears twice");
    std::vector<LapToolAnnotation>& tools = out[index];
    size_t tpos = 0;
    std::string tool_text;
    while (NextElement(frame, "tool", tpos, tool_text, source)) {
      std::istringstream in(tool_text);
      LapToolAnnotation t;
      std::string rest;
      if (!(in >> t.row >> t.col >> t.scale_px >> t.angle_rad) || (in >> rest) || !std::isfinite(t.row) ||
          !std::isfinite(t.col) || !std::isfinite(t.scale_px) || !std::isfinite(t.angle_rad)) {
        throw std::invalid_argument(source + ": frame " + std::to_string(index) + ": <tool> '" + tool_text +
                                    "' is not four numbers 'row col scale angle'");
      }
      tools.push_back(t);
    }
  }
  if (out.empty()) throw std::invalid_argument(source + ": no <frame> elements");
  return out;
}

LapAnnotations ReadLapAnnotations(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read annotation file " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return ParseLapAnnotations(text.str(), path.string());
}

LapScore ScoreLapTracking(const LapAnnotations& annotations,
                          const std::map<long long, std::vector<LapEstimate>>& estimates,
                          const std::vector<int>& thresholds_px) {
  constexpr double kPi = 3.14159265358979323846;
  LapScore score;
  std::vector<double> angles;
  double sum = 0;
  for (const auto& [frame, found] : estimates) {
    ++score.frames;
    const auto it = annotations.find(frame);
    if (it == annotations.end()) continue;
    for (const LapToolAnnotation& a : it->second) {
      ++score.annotations;
      const LapEstimate* best = nullptr;
      double best_d = std::numeric_limits<double>::infinity();
      for (const LapEstimate& e : found) {
        const double d = std::hypot(e.x - a.col, e.y - a.row);
        if (d < best_d) {
          best_d = d;
          best = &e;
        }
      }
      score.errors_px.push_back(best_d);
      if (!best) continue;
      ++score.matched;
      sum += best_d;
      const double est = std::atan2(best->dir_y, best->dir_x);
      double diff = std::fmod(std::abs(est - a.angle_rad), kPi);
      angles.push_back(std::min(diff, kPi - diff) * 180.0 / kPi);
    }
  }
  for (int t : thresholds_px) {
    const auto n = std::count_if(score.errors_px.begin(), score.errors_px.end(), [&](double e) { return e <= t; });
    score.within_px.emplace_back(t, score.annotations ? static_cast<double>(n) / score.annotations : 0.0);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  score.mean_px = score.matched ? sum / score.matched : std::numeric_limits<double>::quiet_NaN();
  score.median_px = median(score.errors_px);
  score.angle_median_deg = median(angles);
  return score;
}

}  // namespace st::server
