// smart-trocar bench instrument: the per-frame CPU time of the whole trocar-camera pipeline (ceiling pose
// by the tracker plus the disc marker read by its tracker, as the service runs them) at 640x480 on one thread, against the ceiling pose alone
// measured in the same run on the same frames. Target (issue 5): at most 1.5 ms median.
#include <iostream>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/instrument/disc_detector.h"
#include "vision/instrument/disc_tracker.h"
#include "vision/poster/poster_design.h"
#include "vision/render/trocar_motion.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/rig.h"
#include "vision/timing/thread_cpu_clock.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

namespace {

nlohmann::json Figures(const std::vector<double>& ms) {
  return {{"median_ms", st::analytics::Median(ms)}, {"p95_ms", st::analytics::Percentile(ms, 95.0)}};
}

int BenchInstrument(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench instrument [--frames N] [--seed S]",
                     "Times trocar pose + disc marker per frame at 640x480 on one thread and prints JSON.");
  args.option("frames", "N", "frames of a pivoting trocar with an instrument", "150").option("seed", "S", "motion and noise seed", "1");
  args.parse(argv);
  const int frames = static_cast<int>(args.get_int("frames"));
  if (frames < 10) throw st::cli::UsageError("--frames must be at least 10");
  cv::setNumThreads(1);

  const auto map = st::vision::DesignPoster(st::vision::PosterDesignOptions{});
  auto scene = std::make_shared<st::vision::CeilingScene>(map, st::vision::RenderPosterArt(map), st::vision::CeilingClutterOptions{});
  const auto camera = st::vision::StandardTrocarCamera();
  const st::vision::TrocarRenderer renderer(camera, scene);
  const Eigen::Isometry3d trocar_from_camera = st::vision::DefaultTrocarFromCamera();
  const st::vision::InstrumentCatalog catalog = st::vision::DefaultInstrumentCatalog();
  st::vision::DiscTracker disc(std::make_shared<const st::vision::DiscDetector>(camera, trocar_from_camera, catalog));
  const st::vision::CrossTarget target(map);

  st::vision::TrocarMotionOptions motion;
  motion.seed = static_cast<std::uint64_t>(args.get_int("seed"));
  const auto& ins = catalog.instruments[7];
  motion.instrument.colour0 = ins.colour0;
  motion.instrument.colour1 = ins.colour1;
  motion.instrument.marker_radius_mm = ins.marker_radius_mm;
  motion.instrument.marker_to_tip_mm = ins.marker_to_tip_mm;
  const auto samples = st::vision::GenerateTrocarMotion(motion, frames);
  std::mt19937_64 rng(motion.seed);
  std::vector<cv::Mat> images;
  std::vector<std::int64_t> t_us;
  for (const auto& s : samples) {
    st::vision::TrocarFrameSpec spec;
    spec.room_from_camera = s.room_from_trocar * trocar_from_camera;
    spec.trocar_from_camera = trocar_from_camera;
    spec.instrument = s.instrument;
    spec.occluders = st::vision::RandomOccluders(rng(), 2, 30, 160, camera.width, camera.height);
    spec.imaging.gain = 0.9;
    spec.imaging.blur_sigma_px = 0.7;
    spec.imaging.noise_sigma = 3;
    spec.imaging.jpeg_quality = 85;
    spec.imaging.noise_seed = rng();
    images.push_back(renderer.Render(spec).image);
    t_us.push_back(static_cast<std::int64_t>(s.t_s * 1e6));
  }
  // Interleaved per frame so that a change in the machine's load touches both measurements alike.
  st::vision::TrocarTracker pose_only(target, camera), pose_and_disc(target, camera);
  std::vector<double> trocar_ms, disc_ms, total_ms;
  int read = 0, posed = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    double a = st::vision::ThreadCpuMs();
    posed += pose_only.Track(images[i], t_us[i]).pose.settled();
    trocar_ms.push_back(st::vision::ThreadCpuMs() - a);
    a = st::vision::ThreadCpuMs();
    const auto tracked = pose_and_disc.Track(images[i], t_us[i]);
    const double mid = st::vision::ThreadCpuMs();
    const auto obs = disc.Read(images[i]);
    const double b = st::vision::ThreadCpuMs();
    disc_ms.push_back(b - mid);
    total_ms.push_back(b - a);
    read += obs.present && tracked.pose.settled();
  }
  const double total = st::analytics::Median(total_ms), baseline = st::analytics::Median(trocar_ms);
  nlohmann::json out = {{"frames", frames},
                        {"size", "640x480"},
                        {"threads", 1},
                        {"frames_with_pose", posed},
                        {"frames_with_pose_and_instrument", read},
                        {"baseline_trocar_pose", Figures(trocar_ms)},
                        {"disc_marker", Figures(disc_ms)},
                        {"trocar_plus_instrument", Figures(total_ms)},
                        {"ratio_total_to_baseline", total / baseline},
                        {"target_median_ms", 1.5},
                        {"meets_target", total <= 1.5}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchInstrument("bench", "instrument",
                                                "per-frame time of trocar pose plus disc marker at 640x480, one thread (JSON)",
                                                BenchInstrument);

}  // namespace
