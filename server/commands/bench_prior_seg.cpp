// smart-trocar bench prior-seg: single-thread time per 640x480 frame of the kinematic-prior segmentation
// and of its stages, against two baselines measured on the same frames in the same run: OpenCV's
// cv::phaseCorrelate of the prior with the likelihood (translation only, what the alignment adds rotation
// and scale to) and the colour likelihood map alone (the least any colour segmentation costs). Also the
// stereo depth map of the tip sphere against cv::StereoSGBM on the whole frame.
#include <nlohmann/json.hpp>

#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/segmentation/prior_segmenter.h"
#include "vision/segmentation/segmentation_scenes.h"
#include "vision/timing/thread_cpu_clock.h"
#include "vision/tissue/tip_depth.h"
#include "vision/tissue/tissue_scenes.h"

namespace {

nlohmann::json Figures(const std::vector<double>& ms) {
  const double median = st::analytics::Median(ms);
  return {{"median_ms", median}, {"p95_ms", st::analytics::Percentile(ms, 95.0)}, {"fps_at_median", 1000.0 / median}};
}

int BenchPriorSeg(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench prior-seg [--frames N] [--seed S]",
                     "Times the kinematic-prior segmentation and the tip-sphere depth on one thread and prints JSON.");
  args.option("frames", "N", "frames per measurement", "40").option("seed", "S", "scene seed", "1");
  args.parse(argv);
  const int frames = static_cast<int>(args.get_int("frames"));
  if (frames < 5) throw st::cli::UsageError("--frames must be at least 5");
  cv::setNumThreads(1);
  st::vision::SegmentationSceneOptions so;
  so.seed = static_cast<std::uint64_t>(args.get_int("seed"));
  const st::vision::SegmentationScenes scenes(so);
  const st::vision::PriorSegmenterOptions options;
  const st::vision::PriorSegmenter segmenter(scenes.camera(), options);
  std::vector<st::vision::SegmentationScene> scene;
  for (int i = 0; i < frames; ++i) scene.push_back(scenes.Make(i));

  std::vector<double> full, likelihood, alignment, phase_correlate;
  for (const auto& s : scene) {
    double t0 = st::vision::ThreadCpuMs();
    const auto r = segmenter.Segment(s.frame.image, s.displaced);
    full.push_back(st::vision::ThreadCpuMs() - t0);
    t0 = st::vision::ThreadCpuMs();
    const auto tissue = st::vision::EstimateTissueColour(s.frame.image, r.prior, options.colour);
    const cv::Mat q = st::vision::ToolLikelihood(s.frame.image, tissue, options.colour);
    likelihood.push_back(st::vision::ThreadCpuMs() - t0);
    t0 = st::vision::ThreadCpuMs();
    (void)st::vision::AlignPrior(r.prior, q, options.alignment, scenes.camera().project(s.displaced.tip_in_camera));
    alignment.push_back(st::vision::ThreadCpuMs() - t0);
    // The baseline at the same work scale the alignment uses.
    cv::Mat u, qs, hann;
    r.prior.convertTo(u, CV_32F, 1.0 / 255.0);
    t0 = st::vision::ThreadCpuMs();
    cv::resize(u, u, cv::Size(), options.alignment.work_scale, options.alignment.work_scale, cv::INTER_AREA);
    cv::resize(q, qs, cv::Size(), options.alignment.work_scale, options.alignment.work_scale, cv::INTER_AREA);
    cv::createHanningWindow(hann, u.size(), CV_32F);
    (void)cv::phaseCorrelate(u, qs, hann);
    phase_correlate.push_back(st::vision::ThreadCpuMs() - t0);
  }

  st::vision::TissueSceneOptions to;
  const st::vision::TissueScenes tissue_scenes(to);
  const st::vision::StereoDisparity disparity{st::vision::StereoDisparityOptions{}};
  std::vector<double> sphere, sgbm_full;
  const int depth_frames = std::max(5, frames / 4);
  for (int i = 0; i < depth_frames; ++i) {
    const auto f = tissue_scenes.Contact(i, 0.0);
    const cv::Mat mask = f.pair.left.mask > 0;
    double t0 = st::vision::ThreadCpuMs();
    (void)st::vision::TipSphereDepth(f.pair.left.image, f.pair.right.image, mask, cv::Mat(), tissue_scenes.camera(), to.baseline_mm,
                                     f.instrument.tip_in_camera, disparity, st::vision::TipSphereOptions{});
    sphere.push_back(st::vision::ThreadCpuMs() - t0);
    const auto& d = disparity.options();
    const int area = d.block_size * d.block_size;
    auto sgbm = cv::StereoSGBM::create(d.min_disparity, d.num_disparities, d.block_size, d.p1_factor * 3 * area, d.p2_factor * 3 * area,
                                       d.disp12_max_diff, 63, d.uniqueness_ratio, d.speckle_window, d.speckle_range, cv::StereoSGBM::MODE_HH);
    cv::Mat out;
    t0 = st::vision::ThreadCpuMs();
    sgbm->compute(f.pair.left.image, f.pair.right.image, out);
    sgbm_full.push_back(st::vision::ThreadCpuMs() - t0);
  }

  const double m_full = st::analytics::Median(full);
  nlohmann::json out = {
      {"frames", frames},
      {"frame_size", {scenes.camera().width, scenes.camera().height}},
      {"prior_segmentation", Figures(full)},
      {"stages", {{"colour_likelihood", Figures(likelihood)}, {"alignment", Figures(alignment)}}},
      {"baselines", {{"colour_likelihood_alone", Figures(likelihood)}, {"cv_phaseCorrelate_translation_only", Figures(phase_correlate)}}},
      {"ratio_to_colour_likelihood_alone", m_full / st::analytics::Median(likelihood)},
      {"alignment_ratio_to_cv_phaseCorrelate", st::analytics::Median(alignment) / st::analytics::Median(phase_correlate)},
      {"tip_sphere_depth", Figures(sphere)},
      {"baseline_sgbm_whole_frame_no_wls", Figures(sgbm_full)},
      {"tip_sphere_ratio_to_whole_frame_sgbm", st::analytics::Median(sphere) / st::analytics::Median(sgbm_full)},
  };
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchPriorSeg("bench", "prior-seg", "single-thread speed of the kinematic-prior segmentation and tip-sphere depth",
                                              BenchPriorSeg);

}  // namespace
