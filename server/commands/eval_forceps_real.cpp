// smart-trocar eval forceps-real: the CRF forceps tracker on the real annotated laparoscopic sequence
// (DIR/frames/*.png and one annotation XML, server/io/lap_annotations.h), where its annotations apply: they
// mark the instrument's head (clevis and jaws) and the shaft direction, not the jaw tips, so the tracker's
// joint is scored against the head and its joint -> shaft direction against the shaft angle; tips and
// opening have no truth there. The detector is the one `track --forceps` uses, trained on rendered frames
// only: this measures how far it carries to a real instrument it has never seen.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/commands/forceps_training_args.h"
#include "server/io/lap_annotations.h"
#include "vision/endoscope/frangi_tracker.h"
#include "vision/forceps/forceps_drawing.h"
#include "vision/forceps/forceps_model.h"
#include "vision/forceps/forceps_tracker.h"

namespace {

namespace fs = std::filesystem;

// The markerless tracker's instrument as a search hint: the one whose head is nearest the last joint, else
// the most confident; its jaw length in the image from its shaft's width at the tip, as the catalogue's
// middle jaw to a 5 mm shaft (the tracker does not know which instrument it sees).
std::optional<st::vision::ForcepsSearchHint> LapTrackerHint(const st::vision::TrackedFrame& frame, const Eigen::Vector2d* last_joint,
                                                            const st::vision::InstrumentRandomisation& catalogue) {
  const st::vision::InstrumentTrack* best = nullptr;
  const auto head = [](const st::vision::InstrumentTrack& t) { return t.head_px.value_or(t.tip_px); };
  for (const auto& t : frame.instruments) {
    if (!best) best = &t;
    else if (last_joint ? (head(t) - *last_joint).norm() < (head(*best) - *last_joint).norm() : t.confidence > best->confidence) best = &t;
  }
  if (!best || !(best->axis.dir.norm() > 0.5)) return std::nullopt;
  st::vision::ForcepsSearchHint hint;
  hint.head_px = head(*best);
  hint.towards_handle = best->axis.dir.normalized();
  const double width_px = std::abs(best->borders[0].signed_distance(best->tip_px) - best->borders[1].signed_distance(best->tip_px));
  const double jaw_mm = 0.5 * (catalogue.jaw_length_mm[0] + catalogue.jaw_length_mm[1]);
  const double shaft_mm = catalogue.shaft_radius_mm[0] + catalogue.shaft_radius_mm[1];  // diameter at the middle radius
  hint.jaw_px = std::isfinite(width_px) ? width_px * jaw_mm / shaft_mm : 0.0;
  return hint;
}

int EvalForcepsReal(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval forceps-real --data DIR [--fov-deg D] [--scale S] [--train-appearance random|toy] [--hint none|lap-tracker] [--draw OUT]",
                     "Tracks DIR/frames/*.png in name order with the CRF forceps tracker (detector trained at start-up on "
                     "rendered frames) and scores its joint against the instrument heads of the annotation XML in DIR, "
                     "as eval lap-tracking does (nearest estimate per annotation; a frame without a pose is a miss). "
                     "Prints JSON {frames, annotations, within_px{10..50}, mean_px, median_px, angle_median_deg, annotated_frames, "
                     "frames_within_px{10..50} (per frame, the nearest annotated head: one tracker follows one instrument), found, fps}.");
  args.option("data", "DIR", "folder with frames/*.png and one annotation .xml", std::nullopt, true)
      .option("fov-deg", "D", "horizontal field of view of the laparoscope, for the 3D jaw model", "70")
      .option("scale", "S", "resize the frames by S before tracking (the detector knows the rendered instrument's pixel size)", "1")
      .option("max-red-minus-green", "L", "colour gate of the part hypotheses, 8-bit levels (<= 0 off; see part_candidates.h)", "28")
      .option("hint", "H", "where to search for a lost instrument first: none, or lap-tracker (the markerless Frangi tracker's "
              "instrument nearest the last joint, else its most confident one; ForcepsSearchHint)", "none")
      .option("draw", "OUT", "write every frame with the pose drawn as PNG")
      .flag("per-frame", "print one line per frame to stderr (status, joint, distance to the nearest annotated head)");
  st::cli::AddForcepsTrainingOptions(args);
  args.parse(argv);
  const fs::path dir = args.get("data");
  const double fov_deg = args.get_double("fov-deg");
  if (!(fov_deg > 10 && fov_deg < 170)) throw st::cli::UsageError("--fov-deg must be in (10, 170)");
  const double scale = args.get_double("scale");
  if (!(scale >= 0.25 && scale <= 4)) throw st::cli::UsageError("--scale must be in [0.25, 4]");
  const st::server::LapSequence sequence = st::server::ListLapSequence(dir);
  const std::vector<fs::path>& frames = sequence.frames;
  const st::server::LapAnnotations truth = st::server::ReadLapAnnotations(sequence.annotations);
  const auto draw = args.get_optional("draw");
  if (draw) fs::create_directories(*draw);

  cv::setNumThreads(1);
  const auto read = [&](const fs::path& file) {
    cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw std::invalid_argument("cannot read frame " + file.string());
    if (scale != 1) cv::resize(image, image, cv::Size(), scale, scale, scale > 1 ? cv::INTER_LINEAR : cv::INTER_AREA);
    return image;
  };
  const cv::Mat first = read(frames.front());
  const st::vision::ForcepsTrainingOptions training = st::cli::ForcepsTrainingFromArgs(args);
  auto model = std::make_shared<const st::vision::ForcepsModel>(st::vision::TrainForcepsModel(training));
  st::vision::ForcepsTrackerOptions options;
  options.camera = st::vision::PinholeCamera::FromFieldOfView(first.cols, first.rows, fov_deg * M_PI / 180.0);
  options.colour_gate.max_red_minus_green = args.get_double("max-red-minus-green");
  st::vision::ForcepsTracker tracker(model, options);
  const std::string hint_source = args.get("hint");
  if (hint_source != "none" && hint_source != "lap-tracker") throw st::cli::UsageError("--hint must be none or lap-tracker");
  st::vision::FrangiTracker lap_tracker(st::vision::FrangiTrackerOptions{});
  Eigen::Vector2d last_joint = Eigen::Vector2d::Zero();
  bool tracking = false;  // last_joint is the last frame's pose
  std::map<long long, std::vector<st::server::LapEstimate>> estimates;
  double seconds = 0;
  int found = 0;
  std::vector<double> frame_errors_px;  // per annotated frame: the joint to the nearest annotated head
  for (const fs::path& file : frames) {
    const cv::Mat image = read(file);
    if (image.size() != first.size()) throw std::invalid_argument(file.string() + " differs in size from the first frame");
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<st::vision::ForcepsSearchHint> hint;
    if (hint_source == "lap-tracker") hint = LapTrackerHint(lap_tracker.track(image), tracking ? &last_joint : nullptr, training.randomisation);
    const st::vision::ForcepsPose pose = tracker.track(image, hint);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tracking = pose.status == st::vision::ForcepsStatus::kOk;
    if (tracking) last_joint = pose.parts.joint;
    auto& list = estimates[st::server::LapFrameNumber(file)];
    if (pose.status == st::vision::ForcepsStatus::kOk) {
      ++found;
      const Eigen::Vector2d d = (pose.parts.shaft - pose.parts.joint).normalized();
      list.push_back({pose.parts.joint.x() / scale, pose.parts.joint.y() / scale, d.x(), d.y()});
    }
    double nearest = -1;
    const auto heads = truth.find(st::server::LapFrameNumber(file));
    if (heads != truth.end() && pose.status == st::vision::ForcepsStatus::kOk)
      for (const auto& h : heads->second) {
        const double d = std::hypot(pose.parts.joint.x() / scale - h.col, pose.parts.joint.y() / scale - h.row);
        if (nearest < 0 || d < nearest) nearest = d;
      }
    if (heads != truth.end() && !heads->second.empty()) frame_errors_px.push_back(nearest < 0 ? INFINITY : nearest);
    if (args.is_set("per-frame")) {
      std::cerr << file.stem().string() << (pose.status == st::vision::ForcepsStatus::kOk ? " ok" : " lost") << " joint "
                << pose.parts.joint.x() / scale << " " << pose.parts.joint.y() / scale << " head_px " << nearest << " conf " << pose.confidence
                << " tips " << pose.tip_hypotheses.size() << "\n";
    }
    if (draw) {
      cv::Mat out = image.clone();
      st::vision::DrawForcepsPose(out, pose, nullptr);
      cv::imwrite((fs::path(*draw) / ("forceps_real_" + file.stem().string() + ".png")).string(), out);
    }
  }
  const st::server::LapScore score = st::server::ScoreLapTracking(truth, estimates, {10, 20, 30, 40, 50});
  nlohmann::ordered_json out = st::server::ToJson(score);
  // One tracker follows one instrument, and the sequence annotates two in many frames: per frame, the joint
  // against whichever annotated head is nearest, a frame without a pose a miss.
  nlohmann::ordered_json per_frame;
  for (int t : {10, 20, 30, 40, 50}) {
    const auto n = std::count_if(frame_errors_px.begin(), frame_errors_px.end(), [&](double e) { return e <= t; });
    per_frame[std::to_string(t)] = frame_errors_px.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(frame_errors_px.size());
  }
  out["annotated_frames"] = frame_errors_px.size();
  out["frames_within_px"] = per_frame;
  out["found"] = found;
  out["fps"] = seconds > 0 ? static_cast<double>(frames.size()) / seconds : 0.0;
  std::cout << out.dump() << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalForcepsReal("eval", "forceps-real", "the CRF forceps tracker's joint on an annotated real laparoscopic sequence",
                                                EvalForcepsReal);

}  // namespace
