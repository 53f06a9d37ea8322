// smart-trocar bench render: trocar-camera frames per second at 640x480 on one core, for the ceiling
// geometry alone and for full frames under the standard conditions, against OpenCV's warpPerspective of
// the same poster (no distortion, no area filtering) measured in the same run.
#include <iostream>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/geometry/ceiling_pose.h"
#include "vision/poster/poster_design.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/rig.h"
#include "vision/timing/thread_cpu_clock.h"

namespace {

// Thread CPU time: on a shared machine the wall clock counts other processes' turns; the CPU time of this
// thread is what one core spends on a frame.
struct Clock {
  using time_point = double;
  static double now() { return st::vision::ThreadCpuMs(); }
};

double Ms(double a, double b) { return b - a; }

nlohmann::json Figures(const std::vector<double>& ms) {
  const double median = st::analytics::Median(ms);
  return {{"median_ms", median}, {"p95_ms", st::analytics::Percentile(ms, 95.0)}, {"fps_at_median", 1000.0 / median}};
}

int BenchRender(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench render [--frames N] [--seed S]",
                     "Times the trocar renderer at 640x480 on one thread and prints JSON.");
  args.option("frames", "N", "frames per measurement", "300").option("seed", "S", "pose and noise seed", "1");
  args.parse(argv);
  const int frames = static_cast<int>(args.get_int("frames"));
  if (frames < 10) throw st::cli::UsageError("--frames must be at least 10");
  cv::setNumThreads(1);

  st::vision::PosterDesignOptions design;
  design.px_per_mm = 4.0;
  const auto map = st::vision::DesignPoster(design);
  const cv::Mat art = st::vision::RenderPosterArt(map);
  auto scene = std::make_shared<st::vision::CeilingScene>(map, art, st::vision::CeilingClutterOptions{});
  const auto camera = st::vision::StandardTrocarCamera();
  const st::vision::TrocarRenderer renderer(camera, scene);

  std::mt19937_64 rng(static_cast<std::uint64_t>(args.get_int("seed")));
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < frames; ++i)
    poses.push_back(st::vision::LookingUpPose({300 * uni(rng), 300 * uni(rng), 1400 + 300 * uni(rng)}, M_PI * uni(rng), 0.35 * uni(rng), 0.35 * uni(rng)));

  st::vision::InstrumentState instrument;
  instrument.insertion_mm = 150;
  auto spec_for = [&](int i, int jpeg) {
    st::vision::TrocarFrameSpec spec;
    spec.room_from_camera = poses[static_cast<size_t>(i)];
    spec.instrument = instrument;
    spec.trocar_from_camera = st::vision::DefaultTrocarFromCamera();
    spec.occluders = st::vision::RandomOccluders(static_cast<std::uint64_t>(i), 2, 30, 160, camera.width, camera.height);
    spec.imaging.gain = 0.9;
    spec.imaging.blur_sigma_px = 0.7;
    spec.imaging.noise_sigma = 3;
    spec.imaging.noise_seed = static_cast<std::uint64_t>(i);
    spec.imaging.jpeg_quality = jpeg;
    return spec;
  };
  // The baseline: the homography of the poster plane into an ideal camera (no distortion, no area
  // filtering, no effects), warped by OpenCV with bilinear sampling.
  auto homography = [&](int i) {
    const Eigen::Isometry3d camera_from_room = poses[static_cast<size_t>(i)].inverse();
    const Eigen::Matrix3d K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(camera.camera_matrix().val);
    Eigen::Matrix3d Hm;
    Hm.col(0) = camera_from_room.linear().col(0) * map.mm_per_px;
    Hm.col(1) = -camera_from_room.linear().col(1) * map.mm_per_px;
    Hm.col(2) = camera_from_room * Eigen::Vector3d(map.png_top_left_mm.x(), map.png_top_left_mm.y(), 0);
    const Eigen::Matrix3d H = K * Hm;
    cv::Matx33d Hcv;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Hcv(r, c) = H(r, c);
    return Hcv;
  };
  const cv::Mat profile = st::vision::MakeVignetteProfile(camera.width, camera.height);
  // Interleaved per pose, so that a change in the machine's load touches every measurement alike.
  std::vector<double> ceiling_ms, full_ms, full_jpeg_ms, warp_ms, imaging_ms, jpeg_ms;
  cv::Mat image, warped;
  // Full frames render as a sequence does, into the previous frame's buffers.
  st::vision::TrocarFrame frame, frame_jpeg;
  for (int i = 0; i < frames; ++i) {
    auto a = Clock::now();
    renderer.RenderCeiling(poses[static_cast<size_t>(i)], image);
    ceiling_ms.push_back(Ms(a, Clock::now()));
    {
      const auto spec = spec_for(i, 0);
      a = Clock::now();
      renderer.Render(spec, frame);
      full_ms.push_back(Ms(a, Clock::now()));
    }
    {
      const auto spec = spec_for(i, 85);
      a = Clock::now();
      renderer.Render(spec, frame_jpeg);
      full_jpeg_ms.push_back(Ms(a, Clock::now()));
    }
    // Breakdown: the imaging effects alone (blur, gain, white balance, vignetting, noise), then the JPEG trip.
    cv::Mat img = image.clone();
    a = Clock::now();
    st::vision::ApplyImaging(img, spec_for(i, 0).imaging, profile);
    imaging_ms.push_back(Ms(a, Clock::now()));
    st::vision::ImagingOptions only_jpeg;
    only_jpeg.vignetting = 0;
    only_jpeg.jpeg_quality = 85;
    a = Clock::now();
    st::vision::ApplyImaging(img, only_jpeg, cv::Mat());
    jpeg_ms.push_back(Ms(a, Clock::now()));
    const cv::Matx33d H = homography(i);
    a = Clock::now();
    cv::warpPerspective(art, warped, H, cv::Size(camera.width, camera.height), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(230, 230, 230));
    warp_ms.push_back(Ms(a, Clock::now()));
  }
  nlohmann::json out;
  out["image"] = {camera.width, camera.height};
  out["threads"] = 1;
  out["clock"] = "CLOCK_THREAD_CPUTIME_ID (CPU time of the rendering thread: excludes time other processes hold the core, though a loaded machine still slows it through shared caches and SMT; compare the ratios against the baseline measured interleaved in the same run)";
  out["frames"] = frames;
  out["ceiling_only"] = Figures(ceiling_ms);
  out["full_frame_standard_no_jpeg"] = Figures(full_ms);
  out["full_frame_standard_jpeg85"] = Figures(full_jpeg_ms);
  out["baseline_opencv_warpPerspective"] = Figures(warp_ms);
  out["breakdown_imaging_effects"] = Figures(imaging_ms);
  out["breakdown_jpeg85_round_trip"] = Figures(jpeg_ms);
  out["ratio_full_jpeg_vs_baseline_time"] = st::analytics::Median(full_jpeg_ms) / st::analytics::Median(warp_ms);
  out["ratio_ceiling_vs_baseline_time"] = st::analytics::Median(ceiling_ms) / st::analytics::Median(warp_ms);
  out["target_fps"] = 100;
  out["meets_target_full_frame_jpeg"] = 1000.0 / st::analytics::Median(full_jpeg_ms) >= 100.0;
  out["meets_target_full_frame_no_jpeg"] = 1000.0 / st::analytics::Median(full_ms) >= 100.0;
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchRender("bench", "render", "trocar renderer frames per second at 640x480, one core", BenchRender);

}  // namespace
