// smart-trocar bench endoscope: single-thread speed of the two endoscope trackers, against a baseline
// measured on the same frames in the same run (monocular: OpenCV's Canny + probabilistic Hough, the
// gradient pipeline the Frangi paper compares with; stereo: OpenCV's block-matching disparity map, the
// full stereo correspondence the stereo paper avoids).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "vision/endoscope/frangi_tracker.h"
#include "vision/endoscope/shaft_drawing.h"
#include "vision/endoscope/stereo_tip_tracker.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
// The real frames benchmarked when --data is not given (the working directory is a worktree of /work).
const fs::path kDefaultRealFrames = "../shared/data/lap-tool-tracking";
constexpr double kPi = 3.14159265358979323846;

// Two shafts sweeping over tissue, as seen by camera; the right channel when right_from_left is given.
std::vector<cv::Mat> DrawnFrames(const st::vision::PinholeCamera& camera, int n, const Eigen::Isometry3d* right_from_left) {
  std::vector<cv::Mat> frames;
  const cv::Mat tissue = st::vision::DrawTissueBackground(cv::Size(camera.width, camera.height), 17);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / n;
    cv::Mat image = tissue.clone();
    for (int k = 0; k < 2; ++k) {
      st::vision::DrawnShaft shaft;
      const double z = 60.0 + 60.0 * s + 20.0 * k;
      const double side = k == 0 ? 1.0 : -1.0;
      shaft.tip_in_camera_mm = Eigen::Vector3d(side * 0.1 * z, 0.05 * z * std::sin(6 * s), z);
      shaft.dir_to_handle = Eigen::Vector3d(side * std::cos(0.4 * s), -0.5 + 0.3 * s, -0.3).normalized();
      shaft.bgr = k == 0 ? cv::Scalar(60, 60, 60) : cv::Scalar(120, 115, 110);
      if (right_from_left) {
        shaft.tip_in_camera_mm = *right_from_left * shaft.tip_in_camera_mm;
        shaft.dir_to_handle = right_from_left->linear() * shaft.dir_to_handle;
      }
      st::vision::DrawShaft(image, camera, shaft);
    }
    frames.push_back(image);
  }
  return frames;
}

// Frame rate by the wall clock and by the thread's CPU time. On a machine shared with other jobs the
// wall clock also counts the time the thread waited for a core; the CPU rate is the tracker's own.
struct Rate {
  double wall_fps = 0, cpu_fps = 0;
};

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <typename Fn>
Rate Fps(int frames, int repeats, Fn&& fn) {
  const auto t0 = Clock::now();
  const double c0 = ThreadCpuSeconds();
  for (int r = 0; r < repeats; ++r) {
    for (int i = 0; i < frames; ++i) fn(i);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double c = ThreadCpuSeconds() - c0;
  return {s > 0 ? frames * repeats / s : 0.0, c > 0 ? frames * repeats / c : 0.0};
}

int BenchEndoscope(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar bench endoscope [--frames N] [--repeats R] [--data DIR]",
                     "Single-thread frame rates (cv::setNumThreads(1)) of the monocular Frangi tracker at 720x576 "
                     "and the stereo tip tracker at 2x640x480 on drawn scenes of two shafts over tissue, and the monocular "
                     "tracker on real frames (monocular_real: DIR/frames/*.png of --data, else "
                     "../shared/data/lap-tool-tracking when present, resized to 720x576), each "
                     "with a baseline on the same frames and its ratio. fps is by the wall clock, cpu_fps by the "
                     "thread's CPU time (what the tracker costs when the machine is shared); meets_target compares "
                     "cpu_fps. Targets: 100 fps monocular, 60 fps stereo. Prints JSON.");
  args.option("frames", "N", "distinct frames per run", "60")
      .option("repeats", "R", "passes over the frames", "3")
      .option("data", "DIR", "real frames for monocular_real (DIR/frames/*.png)");
  args.parse(argv);
  const int n = static_cast<int>(args.get_int("frames"));
  const int repeats = static_cast<int>(args.get_int("repeats"));
  if (n < 1 || repeats < 1) throw st::cli::UsageError("--frames and --repeats must be at least 1");
  cv::setNumThreads(1);

  // Monocular: drawn frames, and real ones (resized to 720x576) when there are any.
  const auto mono_camera = st::vision::PinholeCamera::FromFieldOfView(720, 576, 70.0 * kPi / 180.0);
  auto monocular = [&](const std::vector<cv::Mat>& mono, const std::string& source) {
    const int mono_n = static_cast<int>(mono.size());
    st::vision::FrangiTrackerOptions mono_options;
    mono_options.camera = mono_camera;
    st::vision::FrangiTracker frangi(mono_options);
    size_t found = 0;
    const Rate mono_fps = Fps(mono_n, repeats, [&](int i) { found += frangi.track(mono[static_cast<size_t>(i)]).instruments.size(); });
    const Rate canny_fps = Fps(mono_n, repeats, [&](int i) {
      cv::Mat grey, edges;
      cv::cvtColor(mono[static_cast<size_t>(i)], grey, cv::COLOR_BGR2GRAY);
      cv::Canny(grey, edges, 30, 90);
      std::vector<cv::Vec4i> lines;
      cv::HoughLinesP(edges, lines, 1, kPi / 180, 60, 60, 10);
    });
    return nlohmann::ordered_json{{"size", "720x576"},        {"source", source},
                                  {"frames", mono_n * repeats}, {"fps", mono_fps.wall_fps}, {"cpu_fps", mono_fps.cpu_fps},
                                  {"instruments_per_frame", static_cast<double>(found) / (mono_n * repeats)},
                                  {"baseline", "canny+houghlinesp"}, {"baseline_fps", canny_fps.wall_fps},
                                  {"baseline_cpu_fps", canny_fps.cpu_fps},
                                  {"ratio_to_baseline", canny_fps.cpu_fps > 0 ? mono_fps.cpu_fps / canny_fps.cpu_fps : 0.0},
                                  {"target_fps", 100},     {"meets_target", mono_fps.cpu_fps >= 100}};
  };
  nlohmann::ordered_json out;
  out["threads"] = 1;
  out["monocular"] = monocular(DrawnFrames(mono_camera, n, nullptr), "drawn");
  // Real frames: --data, else the annotated laparoscopic sequence of ../shared/data when present.
  std::optional<fs::path> data;
  if (const auto given = args.get_optional("data")) {
    data = *given;
  } else if (fs::is_directory(kDefaultRealFrames / "frames")) {
    data = kDefaultRealFrames;
  }
  if (data) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(*data / "frames")) {
      if (e.path().extension() == ".png") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<cv::Mat> real;
    for (const auto& f : files) {
      if (static_cast<int>(real.size()) >= n) break;
      cv::Mat image = cv::imread(f.string(), cv::IMREAD_COLOR);
      if (image.empty()) throw std::invalid_argument("cannot read " + f.string());
      cv::resize(image, image, cv::Size(720, 576), 0, 0, cv::INTER_LINEAR);
      real.push_back(image);
    }
    if (real.empty()) throw std::invalid_argument("no PNG frames in " + (*data / "frames").string());
    out["monocular_real"] = monocular(real, data->string());
  }

  // Stereo.
  st::vision::StereoCamera stereo;
  stereo.left = st::vision::PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  stereo.right = stereo.left;
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0, 0);
  const auto lefts = DrawnFrames(stereo.left, n, nullptr);
  const auto rights = DrawnFrames(stereo.right, n, &stereo.right_from_left);
  st::vision::StereoTipTracker tips(stereo, st::vision::StereoTipTrackerOptions{});
  size_t stereo_found = 0;
  const Rate stereo_fps = Fps(n, repeats, [&](int i) {
    stereo_found += tips.track(lefts[static_cast<size_t>(i)], rights[static_cast<size_t>(i)]).instruments.size();
  });
  auto bm = cv::StereoBM::create(64, 15);
  const Rate bm_fps = Fps(n, repeats, [&](int i) {
    cv::Mat gl, gr, disparity;
    cv::cvtColor(lefts[static_cast<size_t>(i)], gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(rights[static_cast<size_t>(i)], gr, cv::COLOR_BGR2GRAY);
    bm->compute(gl, gr, disparity);
  });

  out["stereo"] = {{"size", "2x640x480"},        {"source", "drawn"},
                   {"frames", n * repeats},        {"fps", stereo_fps.wall_fps}, {"cpu_fps", stereo_fps.cpu_fps},
                   {"instruments_per_frame", static_cast<double>(stereo_found) / (n * repeats)},
                   {"baseline", "stereo_bm_64"},    {"baseline_fps", bm_fps.wall_fps},
                   {"baseline_cpu_fps", bm_fps.cpu_fps},
                   {"ratio_to_baseline", bm_fps.cpu_fps > 0 ? stereo_fps.cpu_fps / bm_fps.cpu_fps : 0.0},
                   {"target_fps", 60},           {"meets_target", stereo_fps.cpu_fps >= 60}};
  std::cout << out.dump() << "\n";
  return 0;
}

const st::cli::RegisterCommand kBenchEndoscope("bench", "endoscope", "single-thread speed of the endoscope trackers",
                                               BenchEndoscope);

}  // namespace
