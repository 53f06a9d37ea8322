#include "server/track/trocar_tracking.h"

#include <fstream>
#include <memory>
#include <cstdio>
#include <stdexcept>

#include "server/io/frame_source.h"
#include "server/io/pose_csv.h"
#include "server/io/tool_csv.h"
#include "server/track/tool_tracking.h"
#include "vision/camera/camera_model.h"
#include "vision/poster/poster_map.h"
#include "vision/trocar/aruco_target.h"
#include "vision/rig/rig.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/markerless_rotation.h"
#include "vision/trocar/trocar_tracker.h"

namespace st::server {

namespace {

std::pair<double, double> ParseArea(const std::string& text) {
  const auto x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    std::size_t u1 = 0, u2 = 0;
    const double w = std::stod(text.substr(0, x), &u1), h = std::stod(text.substr(x + 1), &u2);
    if (u1 != x || u2 != text.size() - x - 1 || !(w > 0) || !(h > 0)) throw std::invalid_argument("");
    return {w, h};
  } catch (const std::exception&) {
    throw std::invalid_argument("area must be WxH in mm, e.g. 1500x1200, got '" + text + "'");
  }
}

cv::Rect ParseRegion(const std::string& text) {
  int v[4];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 || v[2] <= 0 || v[3] <= 0)
    throw std::invalid_argument("region must be X,Y,W,H in pixels with W and H positive, got '" + text + "'");
  return {v[0], v[1], v[2], v[3]};
}

// The pose of each frame, from whichever target the job names: the room pose from the poster or an ArUco
// board, or the markerless rotation (with the camera centre the pivot constraint implies) in the first
// frame's camera frame.
class PoseSource {
 public:
  PoseSource(const TrocarTrackingJob& job, const vision::PinholeCamera& camera, const std::optional<vision::Rig>& rig) {
    const int targets = job.poster.has_value() + job.aruco_area.has_value() + job.markerless_roi.has_value();
    if (targets != 1) throw std::invalid_argument("give exactly one target: --poster MAP, --aruco-area WxH or --markerless X,Y,W,H");
    if (job.markerless_roi) {
      if (!rig) throw std::invalid_argument("the markerless mode needs --rig RIG (the pivot point in the camera frame)");
      if (job.tools) throw std::invalid_argument("--tools needs the room pose: use --poster or --aruco-area, not --markerless");
      pivot_in_camera_ = rig->trocar_from_camera.inverse().translation();
      vision::MarkerlessOptions options;
      options.roi = ParseRegion(*job.markerless_roi);
      markerless_ = std::make_unique<vision::MarkerlessRotationTracker>(camera, pivot_in_camera_, options);
      return;
    }
    if (job.poster) target_ = std::make_unique<vision::CrossTarget>(vision::LoadPosterMap(*job.poster));
    else {
      const auto [w, h] = ParseArea(*job.aruco_area);
      target_ = std::make_unique<vision::ArucoTarget>(w, h);
    }
    vision::TrocarTrackerOptions options;
    options.tracking_mode = job.tracking_mode;
    tracker_ = std::make_unique<vision::TrocarTracker>(*target_, camera, options);
  }

  void Fill(const cv::Mat& image, std::int64_t t_us, PoseRow& row) {
    if (markerless_) {
      const vision::MarkerlessFrame m = markerless_->Track(image);
      row.valid = m.ok;
      row.room_from_camera.linear() = m.reference_from_camera;
      row.room_from_camera.translation() = pivot_in_camera_ - m.reference_from_camera * pivot_in_camera_;
      row.rms_px = m.rms_px;
      row.points = m.anchored > 0 ? m.anchored : m.inliers;
      return;
    }
    const vision::TrackedFrame tracked = tracker_->Track(image, t_us);
    row.valid = tracked.pose.settled();
    row.room_from_camera = tracked.pose.room_from_camera;
    row.rms_px = tracked.pose.rms_px;
    row.points = tracked.pose.points;
  }

 private:
  std::unique_ptr<vision::CeilingTarget> target_;
  std::unique_ptr<vision::TrocarTracker> tracker_;
  std::unique_ptr<vision::MarkerlessRotationTracker> markerless_;
  Eigen::Vector3d pivot_in_camera_ = Eigen::Vector3d::Zero();
};

}  // namespace

TrocarTrackingSummary RunTrocarTracking(const TrocarTrackingJob& job) {
  if (job.video.has_value() == job.frames.has_value()) throw std::invalid_argument("give exactly one of --video or --frames");
  const vision::PinholeCamera camera = vision::LoadCamera(job.camera);
  if (job.tools.has_value() != job.catalog.has_value() || (job.tools && !job.rig))
    throw std::invalid_argument("instrument tracking needs all of --rig, --catalog and --tools");
  std::optional<vision::Rig> rig;
  if (job.rig) {
    rig = vision::LoadRig(*job.rig);
    if (rig->camera.width != camera.width || rig->camera.height != camera.height)
      throw std::invalid_argument(job.rig->string() + ": its camera is not the size of " + job.camera.string());
  }
  PoseSource poses(job, camera, rig);
  std::optional<ToolTracking> tools;
  if (job.tools) tools.emplace(*rig, vision::LoadInstrumentCatalog(*job.catalog));
  auto source = job.video ? FrameSource::Video(*job.video, job.fps) : FrameSource::Folder(*job.frames, job.fps);

  const std::filesystem::path tmp = job.out.string() + ".partial";
  const std::filesystem::path tools_tmp = job.tools ? std::filesystem::path(job.tools->string() + ".partial") : std::filesystem::path();
  TrocarTrackingSummary summary;
  {
    std::ofstream out(tmp);
    if (!out) throw std::invalid_argument(job.out.string() + ": cannot be written");
    WritePoseCsvHeader(out);
    std::ofstream tools_out;
    if (tools) {
      tools_out.open(tools_tmp);
      if (!tools_out) throw std::invalid_argument(job.tools->string() + ": cannot be written");
      WriteToolCsvHeader(tools_out);
    }
    try {
      while (auto frame = source->Next()) {
        if (frame->image.cols != camera.width || frame->image.rows != camera.height)
          throw std::invalid_argument(frame->name + ": frame is " + std::to_string(frame->image.cols) + "x" +
                                      std::to_string(frame->image.rows) + " but " + job.camera.string() + " is " +
                                      std::to_string(camera.width) + "x" + std::to_string(camera.height));
        PoseRow row;
        row.frame = frame->index;
        row.t_us = frame->t_us;
        poses.Fill(frame->image, frame->t_us, row);
        WritePoseCsvRow(out, row);
        ++summary.frames;
        summary.valid += row.valid;
        if (tools) {
          const ToolRow tool = tools->Row(frame->index, frame->t_us, frame->image,
                                          row.valid ? std::optional<Eigen::Isometry3d>(row.room_from_camera) : std::nullopt);
          WriteToolCsvRow(tools_out, tool);
          summary.instrument_frames += tool.sample.present();
        }
      }
    } catch (...) {
      out.close();
      std::filesystem::remove(tmp);
      if (tools) {
        tools_out.close();
        std::filesystem::remove(tools_tmp);
      }
      throw;
    }
    if (!out.flush()) throw std::invalid_argument(job.out.string() + ": write failed");
    if (tools && !tools_out.flush()) throw std::invalid_argument(job.tools->string() + ": write failed");
  }
  std::filesystem::rename(tmp, job.out);
  if (tools) std::filesystem::rename(tools_tmp, *job.tools);
  return summary;
}

}  // namespace st::server
