#include "server/eval/trocar_harness.h"

#include <memory>
#include <opencv2/core/utility.hpp>
#include <random>

#include "analytics/stats/summary.h"
#include "vision/geometry/ceiling_pose.h"
#include "vision/poster/poster_design.h"
#include "vision/render/standard_conditions.h"
#include "vision/rig/rig.h"
#include "vision/timing/thread_cpu_clock.h"
#include "vision/trocar/aruco_target.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

namespace st::server {

namespace {

struct Accumulator {
  PipelineFigures figures;
  std::vector<double> rot, pos, ms;

  void Add(const vision::TrackedFrame& tracked, const Eigen::Isometry3d& truth, double ms_taken) {
    ++figures.frames;
    figures.full_detections += tracked.full_detection;
    ms.push_back(ms_taken);
    if (!tracked.pose.settled()) return;  // an unsettled ambiguity is no measurement
    ++figures.valid;
    rot.push_back(vision::RotationErrorRad(tracked.pose.room_from_camera, truth) * 180.0 / M_PI);
    pos.push_back(vision::TranslationErrorMm(tracked.pose.room_from_camera, truth));
  }

  PipelineFigures Finish() {
    using analytics::Median;
    using analytics::Percentile;
    if (!rot.empty()) {
      figures.rotation_median_deg = Median(rot);
      figures.rotation_p95_deg = Percentile(rot, 95);
      figures.rotation_max_deg = Percentile(rot, 100);
      figures.position_median_mm = Median(pos);
      figures.position_p95_mm = Percentile(pos, 95);
    }
    if (!ms.empty()) {
      figures.time_median_ms = Median(ms);
      figures.time_p95_ms = Percentile(ms, 95);
    }
    return figures;
  }
};

}  // namespace

nlohmann::json PipelineFigures::ToJson() const {
  return {{"pipeline", name},
          {"frames", frames},
          {"valid_fraction", frames ? static_cast<double>(valid) / frames : 0.0},
          {"full_detections", full_detections},
          {"rotation_deg", {{"median", rotation_median_deg}, {"p95", rotation_p95_deg}, {"max", rotation_max_deg}}},
          {"position_mm", {{"median", position_median_mm}, {"p95", position_p95_mm}}},
          {"time_ms", {{"median", time_median_ms}, {"p95", time_p95_ms}}}};
}

nlohmann::json TrocarHarnessResult::ToJson() const {
  nlohmann::json j = {{"cross", cross.ToJson()}};
  if (aruco) {
    j["aruco"] = aruco->ToJson();
    j["cross_over_aruco"] = {
        {"time_median", aruco->time_median_ms > 0 ? cross.time_median_ms / aruco->time_median_ms : 0.0},
        {"rotation_median", aruco->rotation_median_deg > 0 ? cross.rotation_median_deg / aruco->rotation_median_deg : 0.0},
        {"position_median", aruco->position_median_mm > 0 ? cross.position_median_mm / aruco->position_median_mm : 0.0}};
  }
  return j;
}

TrocarHarnessResult RunTrocarHarness(const TrocarHarnessOptions& options) {
  if (options.trajectories < 1 || options.frames < 1) throw std::invalid_argument("trajectories and frames must be positive");
  cv::setNumThreads(1);  // single thread, as the issue measures
  const vision::PinholeCamera camera = vision::StandardTrocarCamera();
  const vision::CeilingClutterOptions clutter;
  const vision::PosterMap map = vision::DesignPoster(vision::PosterDesignOptions{});
  const auto cross_scene = std::make_shared<vision::CeilingScene>(map, vision::RenderPosterArt(map), clutter);
  const vision::TrocarRenderer cross_renderer(camera, cross_scene);
  const vision::CrossTarget cross_target(map);
  vision::TrocarTrackerOptions tracker_options;
  tracker_options.tracking_mode = options.tracking_mode;

  // The ArUco baseline on the same printed area as the poster.
  const double area_w = map.area_max_mm.x() - map.area_min_mm.x(), area_h = map.area_max_mm.y() - map.area_min_mm.y();
  std::unique_ptr<vision::ArucoTarget> aruco_target;
  std::unique_ptr<vision::TrocarRenderer> aruco_renderer;
  if (options.aruco) {
    aruco_target = std::make_unique<vision::ArucoTarget>(area_w, area_h);
    constexpr double kPxPerMm = 2.0;
    Eigen::Vector2d top_left;
    const cv::Mat art = aruco_target->DrawArt(kPxPerMm, &top_left);
    aruco_renderer = std::make_unique<vision::TrocarRenderer>(
        camera, std::make_shared<vision::CeilingScene>(vision::PlanarTexture(art, top_left, 1.0 / kPxPerMm), clutter));
  }

  Accumulator cross_acc, aruco_acc;
  cross_acc.figures.name = options.tracking_mode ? "cross poster, tracking mode" : "cross poster, full detection";
  aruco_acc.figures.name = "OpenCV ArUco grid board";
  std::mt19937 rng(static_cast<std::mt19937::result_type>(options.seed));
  for (int t = 0; t < options.trajectories; ++t) {
    vision::TrocarTracker cross_tracker(cross_target, camera, tracker_options);
    std::optional<vision::TrocarTracker> aruco_tracker;
    if (aruco_target) aruco_tracker.emplace(*aruco_target, camera, tracker_options);
    const auto path = vision::StandardTrajectory(rng, options.frames);
    for (int f = 0; f < options.frames; ++f) {
      const vision::TrocarFrameSpec spec = vision::StandardFrameSpec(path[static_cast<std::size_t>(f)], rng);
      const auto t_us = static_cast<std::int64_t>(f * 1e6 / 30.0);
      vision::TrocarFrame frame = cross_renderer.Render(spec);
      if (options.obstruct_all_but_two) {
        std::vector<std::vector<cv::Point>> keep;
        std::vector<const vision::CrossTruth*> whole;
        for (const auto& c : frame.crosses)
          if (c.visible_points == vision::kCrossFeatureCount) whole.push_back(&c);
        if (whole.size() >= 2) {
          std::shuffle(whole.begin(), whole.end(), rng);
          for (int k = 0; k < 2; ++k) {
            std::vector<cv::Point> pts;
            for (const auto& p : whole[static_cast<std::size_t>(k)]->points_px)
              pts.emplace_back(static_cast<int>(p.x()), static_cast<int>(p.y()));
            keep.push_back(pts);
          }
        }
        vision::ObstructAllBut(frame.image, keep, rng);
      }
      double t0 = vision::ThreadCpuMs();
      const auto tracked = cross_tracker.Track(frame.image, t_us);
      cross_acc.Add(tracked, frame.room_from_camera, vision::ThreadCpuMs() - t0);
      if (aruco_tracker) {
        const vision::TrocarFrame aruco_frame = aruco_renderer->Render(spec);
        t0 = vision::ThreadCpuMs();
        const auto aruco_tracked = aruco_tracker->Track(aruco_frame.image, t_us);
        aruco_acc.Add(aruco_tracked, aruco_frame.room_from_camera, vision::ThreadCpuMs() - t0);
      }
    }
  }
  TrocarHarnessResult result;
  result.cross = cross_acc.Finish();
  if (aruco_target) result.aruco = aruco_acc.Finish();
  return result;
}

}  // namespace st::server
