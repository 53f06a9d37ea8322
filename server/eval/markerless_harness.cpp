#include "server/eval/markerless_harness.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "analytics/stats/summary.h"
#include "vision/poster/poster_design.h"
#include "vision/render/ceiling_scene.h"
#include "vision/render/standard_conditions.h"
#include "vision/render/trocar_motion.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/rig.h"
#include "vision/timing/thread_cpu_clock.h"
#include "vision/trocar/markerless_rotation.h"

namespace st::server {
namespace {

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

}  // namespace

nlohmann::json RunMarkerlessHarness(const MarkerlessHarnessOptions& options) {
  if (options.sequences < 1 || !(options.seconds > 0) || !(options.fps > 0))
    throw std::invalid_argument("markerless harness: sequences, seconds and fps must be positive");
  cv::setNumThreads(1);
  const vision::PinholeCamera camera = vision::StandardTrocarCamera();
  const vision::PosterMap map = vision::DesignPoster(vision::PosterDesignOptions{});
  const vision::TrocarRenderer renderer(
      camera, std::make_shared<vision::CeilingScene>(map, vision::RenderPosterArt(map), vision::CeilingClutterOptions{}));
  const Eigen::Isometry3d trocar_from_camera = vision::DefaultTrocarFromCamera();
  vision::MarkerlessOptions tracker_options;
  tracker_options.roi = cv::Rect(camera.width / 8, camera.height / 8, camera.width * 3 / 4, camera.height * 3 / 4);

  nlohmann::json per_sequence = nlohmann::json::array();
  double worst_max = 0, worst_final = 0;
  long long frames_all = 0, ok_all = 0;
  std::vector<double> times_ms;
  for (int s = 0; s < options.sequences; ++s) {
    vision::MarkerlessRotationTracker tracker(camera, trocar_from_camera.inverse().translation(), tracker_options);
    vision::TrocarMotionOptions motion;
    motion.fps = options.fps;
    motion.seed = options.seed + static_cast<std::uint64_t>(s);
    const auto samples = vision::GenerateTrocarMotion(motion, static_cast<int>(options.seconds * options.fps));
    std::mt19937 rng(static_cast<std::uint32_t>(options.seed * 7919 + static_cast<std::uint64_t>(s)));
    // One exposure per sequence; noise, blur, JPEG and occluders per frame (standard conditions).
    const vision::ImagingOptions exposure = vision::StandardImaging(rng);
    Eigen::Matrix3d room_from_reference = Eigen::Matrix3d::Identity();
    double max_err = 0, final_err = 0, max_motion = 0;
    long long ok = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      vision::TrocarFrameSpec spec = vision::StandardFrameSpec(samples[i].room_from_trocar * trocar_from_camera, rng);
      spec.imaging.gain = exposure.gain;
      spec.imaging.colour_temperature_k = exposure.colour_temperature_k;
      const vision::TrocarFrame frame = renderer.Render(spec);
      const double t0 = vision::ThreadCpuMs();
      const vision::MarkerlessFrame result = tracker.Track(frame.image);
      times_ms.push_back(vision::ThreadCpuMs() - t0);
      if (i == 0) room_from_reference = frame.room_from_camera.linear();
      const Eigen::Matrix3d truth = room_from_reference.transpose() * frame.room_from_camera.linear();
      max_motion = std::max(max_motion, AngleDeg(Eigen::Matrix3d::Identity(), truth));
      if (!result.ok) continue;
      ++ok;
      final_err = AngleDeg(result.reference_from_camera, truth);
      max_err = std::max(max_err, final_err);
    }
    per_sequence.push_back({{"seed", motion.seed}, {"frames", samples.size()}, {"ok_fraction", static_cast<double>(ok) / samples.size()},
                            {"rotation_from_reference_max_deg", max_motion}, {"drift_max_deg", max_err}, {"drift_final_deg", final_err}});
    worst_max = std::max(worst_max, max_err);
    worst_final = std::max(worst_final, final_err);
    frames_all += static_cast<long long>(samples.size());
    ok_all += ok;
  }
  return {{"sequences", per_sequence},
          {"seconds", options.seconds},
          {"fps", options.fps},
          {"ok_fraction", static_cast<double>(ok_all) / std::max<long long>(1, frames_all)},
          {"drift_max_deg", worst_max},
          {"drift_final_deg", worst_final},
          {"target_drift_deg", 0.5},
          {"meets_target", worst_max < 0.5},
          {"time_ms", {{"median", analytics::Median(times_ms)}, {"p95", analytics::Percentile(times_ms, 95)}}}};
}

}  // namespace st::server
