// smart-trocar eval lap-tracking: the monocular Frangi tracker on a real annotated laparoscopic
// sequence (DIR/frames/*.png and one annotation XML in DIR, the format of server/io/lap_annotations.h).
// Frames are tracked in name order as one video; each frame's number is the digits of its file name.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/io/lap_annotations.h"
#include "vision/endoscope/frangi_tracker.h"

namespace {

namespace fs = std::filesystem;

long long FrameNumber(const fs::path& file) {
  std::string digits;
  for (char ch : file.stem().string()) {
    if (std::isdigit(static_cast<unsigned char>(ch))) digits += ch;
  }
  if (digits.empty()) throw std::invalid_argument("frame file name has no frame number: " + file.string());
  return std::stoll(digits);
}

void DrawOverlay(cv::Mat& image, const st::vision::TrackedFrame& frame, const std::vector<st::server::LapToolAnnotation>* truth) {
  auto pt = [](const Eigen::Vector2d& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); };
  for (const auto& inst : frame.instruments) {
    for (const auto& b : inst.borders) {
      cv::line(image, pt(b.point_px - 400 * b.dir), pt(b.point_px + 400 * b.dir), cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    }
    cv::line(image, pt(inst.tip_px), pt(inst.tip_px + 120 * inst.axis.dir), cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::circle(image, pt(inst.tip_px), 4, cv::Scalar(0, 255, 0), 2);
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

int EvalLapTracking(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval lap-tracking --data DIR [--debug-dir OUT]",
                     "Tracks DIR/frames/*.png in name order with the monocular Frangi tracker and scores the "
                     "instrument heads against the annotation XML in DIR (<tool> row col scale angle </tool>). "
                     "Every annotated instrument of a present frame counts, matched to the nearest estimated "
                     "head; one without an estimate is a miss at every threshold and an infinite error in "
                     "median_px; mean_px and angle_median_deg (shaft direction modulo 180 degrees) are over "
                     "matched instruments. fps is the tracker's rate on one thread, image decoding excluded. "
                     "Prints JSON {frames, annotations, within_px{10..50}, mean_px, median_px, "
                     "angle_median_deg, fps}.");
  args.option("data", "DIR", "folder with frames/*.png and one annotation .xml", std::nullopt, true)
      .option("debug-dir", "OUT", "write each frame with estimates (green) and annotations (red) as PNG");
  args.parse(argv);
  const fs::path dir = args.get("data");
  if (!fs::is_directory(dir / "frames")) throw std::invalid_argument("no frames/ folder in " + dir.string());
  std::vector<fs::path> xmls, frames;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".xml") xmls.push_back(e.path());
  }
  if (xmls.size() != 1) {
    throw std::invalid_argument(dir.string() + " must hold exactly one annotation .xml, found " + std::to_string(xmls.size()));
  }
  for (const auto& e : fs::directory_iterator(dir / "frames")) {
    if (e.path().extension() == ".png") frames.push_back(e.path());
  }
  if (frames.empty()) throw std::invalid_argument("no PNG frames in " + (dir / "frames").string());
  std::sort(frames.begin(), frames.end());
  const st::server::LapAnnotations truth = st::server::ReadLapAnnotations(xmls[0]);
  const auto debug = args.get_optional("debug-dir");
  if (debug) fs::create_directories(*debug);

  cv::setNumThreads(1);
  st::vision::FrangiTracker tracker(st::vision::FrangiTrackerOptions{});
  std::map<long long, std::vector<st::server::LapEstimate>> estimates;
  double seconds = 0;
  for (const fs::path& file : frames) {
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw std::invalid_argument("cannot read frame " + file.string());
    const auto t0 = std::chrono::steady_clock::now();
    const st::vision::TrackedFrame result = tracker.track(image);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long long number = FrameNumber(file);
    auto& list = estimates[number];
    for (const auto& inst : result.instruments) {
      list.push_back({inst.tip_px.x(), inst.tip_px.y(), inst.axis.dir.x(), inst.axis.dir.y()});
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
            const double d = std::hypot(inst.tip_px.x() - a.col, inst.tip_px.y() - a.row);
            if (d < best_d) { best_d = d; best = &inst; }
          }
          if (!best) continue;
          const double width = std::abs(best->borders[0].signed_distance(best->tip_px) - best->borders[1].signed_distance(best->tip_px));
          const Eigen::Vector2d off = Eigen::Vector2d(a.col, a.row) - best->tip_px;
          std::cerr << "offset " << number << " " << best_d << " along " << -off.dot(best->axis.dir) / width << " across "
                    << best->axis.signed_distance(Eigen::Vector2d(a.col, a.row)) / width << " width " << width << "\n";
        }
      }
      cv::Mat overlay = image.clone();
      const auto it = truth.find(number);
      DrawOverlay(overlay, result, it == truth.end() ? nullptr : &it->second);
      cv::imwrite((fs::path(*debug) / file.filename()).string(), overlay);
    }
  }
  const std::vector<int> thresholds{10, 20, 30, 40, 50};
  const st::server::LapScore score = st::server::ScoreLapTracking(truth, estimates, thresholds);
  if (debug) {
    // Per annotation, in frame order: the error behind the figures, for looking at the worst frames.
    std::ofstream errors(fs::path(*debug) / "errors.csv");
    errors << "frame,tool,row,col,error_px\n";
    size_t k = 0;
    for (const auto& [number, found] : estimates) {
      const auto it = truth.find(number);
      if (it == truth.end()) continue;
      for (size_t i = 0; i < it->second.size(); ++i, ++k) {
        errors << number << "," << i << "," << it->second[i].row << "," << it->second[i].col << "," << score.errors_px[k] << "\n";
      }
    }
  }
  nlohmann::ordered_json out;
  out["frames"] = score.frames;
  out["annotations"] = score.annotations;
  nlohmann::ordered_json within;
  for (const auto& [t, share] : score.within_px) within[std::to_string(t)] = share;
  out["within_px"] = within;
  out["mean_px"] = score.mean_px;
  out["median_px"] = score.median_px;
  out["angle_median_deg"] = score.angle_median_deg;
  out["fps"] = seconds > 0 ? frames.size() / seconds : 0.0;
  std::cout << out.dump() << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalLapTracking("eval", "lap-tracking",
                                                "Frangi instrument tracking on an annotated laparoscopic sequence",
                                                EvalLapTracking);

}  // namespace
