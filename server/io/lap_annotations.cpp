#include "server/io/lap_annotations.h"

#include <algorithm>
#include <chrono>
#include <iostream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/endoscope/frangi_tracker.h"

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
      score.angle_errors_deg.push_back(std::numeric_limits<double>::quiet_NaN());
      if (!best) continue;
      ++score.matched;
      sum += best_d;
      const double est = std::atan2(best->dir_y, best->dir_x);
      double diff = std::fmod(std::abs(est - a.angle_rad), kPi);
      angles.push_back(std::min(diff, kPi - diff) * 180.0 / kPi);
      score.angle_errors_deg.back() = angles.back();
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


nlohmann::ordered_json ToJson(const LapScore& score) {
  nlohmann::ordered_json out;
  out["frames"] = score.frames;
  out["annotations"] = score.annotations;
  nlohmann::ordered_json within;
  for (const auto& [t, share] : score.within_px) within[std::to_string(t)] = share;
  out["within_px"] = within;
  out["mean_px"] = score.mean_px;
  out["median_px"] = score.median_px;
  out["angle_median_deg"] = score.angle_median_deg;
  return out;
}

LapSequence ListLapSequence(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir / "frames")) throw std::invalid_argument("no frames/ folder in " + dir.string());
  std::vector<fs::path> xmls;
  LapSequence sequence;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".xml") xmls.push_back(e.path());
  if (xmls.size() != 1) throw std::invalid_argument(dir.string() + " must hold exactly one annotation .xml, found " + std::to_string(xmls.size()));
  sequence.annotations = xmls[0];
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    if (e.path().extension() == ".png") sequence.frames.push_back(e.path());
  if (sequence.frames.empty()) throw std::invalid_argument("no PNG frames in " + (dir / "frames").string());
  std::sort(sequence.frames.begin(), sequence.frames.end());
  return sequence;
}

long long LapFrameNumber(const std::filesystem::path& file) {
  std::string digits;
  for (char ch : file.stem().string()) {
    if (std::isdigit(static_cast<unsigned char>(ch))) digits += ch;
  }
  if (digits.empty()) throw std::invalid_argument("frame file name has no frame number: " + file.string());
  return std::stoll(digits);
}

namespace {

namespace fs = std::filesystem;

// The point an annotation of the instrument's head is matched to.
Eigen::Vector2d HeadOf(const st::vision::InstrumentTrack& t) { return t.head_px.value_or(t.tip_px); }

void DrawOverlay(cv::Mat& image, const st::vision::TrackedFrame& frame, const std::vector<LapToolAnnotation>* truth) {
  auto pt = [](const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); };
  for (const auto& inst : frame.instruments) {
    for (const auto& b : inst.borders) {
      cv::line(image, pt(b.point_px - 400 * b.dir), pt(b.point_px + 400 * b.dir), cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    }
    cv::line(image, pt(inst.tip_px), pt(inst.tip_px + 120 * inst.axis.dir), cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::circle(image, pt(inst.tip_px), 4, cv::Scalar(0, 255, 0), 2);
    cv::drawMarker(image, pt(HeadOf(inst)), cv::Scalar(0, 255, 255), cv::MARKER_CROSS, 8, 1);
    cv::putText(image, std::to_string(inst.track_id), pt(inst.tip_px + Eigen::Vector2d(6, -6)), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 255, 0), 1);
  }
  if (!truth) return;
  for (const auto& t : *truth) {
    const Eigen::Vector2d head(t.col, t.row), dir(std::cos(t.angle_rad), std::sin(t.angle_rad));
    cv::circle(image, pt(head), 20, cv::Scalar(0, 0, 255), 1);
    cv::line(image, pt(head), pt(head + 60 * dir), cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
}

}  // namespace

LapEvaluation EvaluateLapSequence(const fs::path& dir, const std::vector<int>& thresholds,
                                  const std::optional<fs::path>& debug_dir) {
  const LapSequence sequence = ListLapSequence(dir);
  const std::vector<fs::path>& frames = sequence.frames;
  const LapAnnotations truth = ReadLapAnnotations(sequence.annotations);
  const auto& debug = debug_dir;
  if (debug) fs::create_directories(*debug);

  std::ofstream offsets;
  if (debug) offsets.open(*debug / "offsets.txt");
  cv::setNumThreads(1);
  // The annotations mark the instrument head (jaws and clevis), not the jaw tips: each is matched to the
  // tracker's head (HeadOf).
  st::vision::FrangiTracker tracker(st::vision::FrangiTrackerOptions{});
  std::map<long long, std::vector<LapEstimate>> estimates;
  double seconds = 0;
  for (const fs::path& file : frames) {
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw std::invalid_argument("cannot read frame " + file.string());
    const auto t0 = std::chrono::steady_clock::now();
    const st::vision::TrackedFrame result = tracker.track(image);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long long number = LapFrameNumber(file);
    auto& list = estimates[number];
    for (const auto& inst : result.instruments) {
      const Eigen::Vector2d head = HeadOf(inst);
      list.push_back({head.x(), head.y(), inst.axis.dir.x(), inst.axis.dir.y()});
    }
    if (debug) {
      // Along-axis (towards the tip) and across offsets of each annotation from its nearest estimate, in
      // shaft widths: how the head rule sits against the annotation's definition.
      const auto it_truth = truth.find(number);
      if (it_truth != truth.end()) {
        for (const auto& a : it_truth->second) {
          const st::vision::InstrumentTrack* best = nullptr;
          double best_d = 1e300;
          for (const auto& inst : result.instruments) {
            const double d = (HeadOf(inst) - Eigen::Vector2d(a.col, a.row)).norm();
            if (d < best_d) { best_d = d; best = &inst; }
          }
          if (!best) continue;
          const double width = std::abs(best->borders[0].signed_distance(best->tip_px) - best->borders[1].signed_distance(best->tip_px));
          const Eigen::Vector2d off = Eigen::Vector2d(a.col, a.row) - HeadOf(*best);
          offsets << "offset " << number << " " << best_d << " along " << -off.dot(best->axis.dir) / width << " across "
                    << best->axis.signed_distance(Eigen::Vector2d(a.col, a.row)) / width << " width " << width << "\n";
        }
      }
      cv::Mat overlay = image.clone();
      const auto it = truth.find(number);
      DrawOverlay(overlay, result, it == truth.end() ? nullptr : &it->second);
      cv::imwrite((fs::path(*debug) / file.filename()).string(), overlay);
    }
  }
  LapEvaluation evaluation;
  evaluation.score = ScoreLapTracking(truth, estimates, thresholds);
  evaluation.fps = seconds > 0 ? frames.size() / seconds : 0.0;
  const LapScore& score = evaluation.score;
  if (debug) {
    // Per annotation, in frame order: the error behind the figures, for looking at the worst frames.
    std::ofstream errors(fs::path(*debug) / "errors.csv");
    errors << "frame,tool,row,col,error_px,angle_error_deg\n";
    size_t k = 0;
    for (const auto& [number, found] : estimates) {
      const auto it = truth.find(number);
      if (it == truth.end()) continue;
      for (size_t i = 0; i < it->second.size(); ++i, ++k) {
        errors << number << "," << i << "," << it->second[i].row << "," << it->second[i].col << "," << score.errors_px[k] << "," << score.angle_errors_deg[k] << "\n";
      }
    }
  }
  return evaluation;
}

}  // namespace st::server
