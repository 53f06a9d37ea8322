// smart-trocar bench forceps: time per 640x480 frame on one thread of the CRF forceps tracker in its
// steady state (region of interest around the last joint), of detection on the whole frame (what every
// frame costs after a loss), against two baselines measured in the same run: the HOG computation alone
// over the whole frame, and the paper's search without the region of interest and without the colour gate
// (the forest on every patch of every frame).
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/commands/forceps_training_args.h"
#include "vision/forceps/forceps_evaluation.h"

namespace {

nlohmann::json Figures(const std::vector<double>& ms) {
  const double median = st::analytics::Median(ms);
  return {{"median_ms", median}, {"p95_ms", st::analytics::Percentile(ms, 95.0)}, {"fps_at_median", 1000.0 / median}};
}

int BenchForceps(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench forceps [--frames N] [--train-frames N] [--seed S] [--appearance A] [--train-appearance T]",
                     "Times the CRF forceps tracker at 640x480 on one thread (tracking, full-frame detection) against\n"
                     "the HOG computation alone and the forest on every patch, and prints JSON.");
  args.option("frames", "N", "frames per measurement", "120").option("train-frames", "N", "rendered training frames", "120")
      .option("seed", "S", "sequence seed", "3")
      .option("appearance", "A", "the sequence's instrument: toy, maryland or random (as eval forceps)", "toy");
  st::cli::AddForcepsTrainingOptions(args);
  args.parse(argv);
  const int frames = static_cast<int>(args.get_int("frames"));
  if (frames < 10) throw st::cli::UsageError("--frames must be at least 10");
  cv::setNumThreads(1);
  st::vision::ForcepsTrainingOptions training = st::cli::ForcepsTrainingFromArgs(args);
  training.frames = static_cast<int>(args.get_int("train-frames"));
  auto model = std::make_shared<const st::vision::ForcepsModel>(st::vision::TrainForcepsModel(training));
  st::vision::ForcepsTrackerOptions options;
  options.camera = st::vision::ForcepsCamera();
  const auto seed = static_cast<std::uint64_t>(args.get_int("seed"));
  const st::vision::LaparoscopeRenderer renderer(options.camera, st::vision::ForcepsTissue(seed + 7));
  std::vector<cv::Mat> images;
  const auto sequence = st::vision::ForcepsSequence(seed, options.camera, frames, -1, st::vision::ForcepsAppearance(args.get("appearance"), seed));
  st::vision::SetForcepsInstrument(options, st::vision::InstrumentGeometryOf(sequence.front().spec.instruments.front()));
  for (const auto& f : sequence) images.push_back(renderer.Render(f.spec).image);

  std::vector<double> tracking, full, hog, ungated;
  int full_frames_in_tracking = 0;
  st::vision::ForcepsTracker tracker(model, options);
  for (const auto& image : images) {
    const double t0 = st::vision::ThreadCpuMs();
    const auto pose = tracker.track(image);
    tracking.push_back(st::vision::ThreadCpuMs() - t0);
    full_frames_in_tracking += pose.full_frame ? 1 : 0;
  }
  for (const auto& image : images) {
    tracker.reset();
    const double t0 = st::vision::ThreadCpuMs();
    tracker.track(image);
    full.push_back(st::vision::ThreadCpuMs() - t0);
  }
  st::vision::ForcepsTrackerOptions no_gate = options;
  no_gate.colour_gate.max_red_minus_green = 0;
  st::vision::ForcepsTracker paper_search(model, no_gate);
  int patches = 0;
  for (const auto& image : images) {
    paper_search.reset();
    const double t0 = st::vision::ThreadCpuMs();
    patches = std::max(patches, paper_search.track(image).patches);
    ungated.push_back(st::vision::ThreadCpuMs() - t0);
  }
  for (const auto& image : images) {
    const double t0 = st::vision::ThreadCpuMs();
    const cv::Mat grey = st::vision::InstrumentChannel(image, model->channel);
    const st::vision::HogField field(grey, cv::Rect(0, 0, grey.cols, grey.rows));
    hog.push_back(st::vision::ThreadCpuMs() - t0);
  }
  const double track_median = st::analytics::Median(tracking);
  nlohmann::json out = {{"frames", frames},
                        {"resolution", "640x480"},
                        {"threads", 1},
                        {"tracking", Figures(tracking)},
                        {"tracking_full_frame_redetections", full_frames_in_tracking},
                        {"full_frame_detection", Figures(full)},
                        {"baseline_hog_field_full_frame", Figures(hog)},
                        {"baseline_full_frame_without_colour_gate", Figures(ungated)},
                        {"baseline_patches_per_frame", patches},
                        {"tracking_over_hog_alone_time_ratio", track_median / st::analytics::Median(hog)},
                        {"tracking_speedup_over_ungated_full_frame", st::analytics::Median(ungated) / track_median},
                        {"full_frame_speedup_over_ungated_full_frame", st::analytics::Median(ungated) / st::analytics::Median(full)}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchForceps("bench", "forceps", "CRF forceps tracker time per 640x480 frame, one thread", BenchForceps);

}  // namespace
