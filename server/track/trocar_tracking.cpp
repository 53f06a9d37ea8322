#include "server/track/trocar_tracking.h"

#include <fstream>
#include <memory>
#include <stdexcept>

#include "server/io/frame_source.h"
#include "server/io/pose_csv.h"
#include "server/io/tool_csv.h"
#include "server/track/tool_tracking.h"
#include "vision/camera/camera_model.h"
#include "vision/poster/poster_map.h"
#include "vision/trocar/aruco_target.h"
#include "vision/trocar/cross_target.h"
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

}  // namespace

TrocarTrackingSummary RunTrocarTracking(const TrocarTrackingJob& job) {
  if (job.video.has_value() == job.frames.has_value()) throw std::invalid_argument("give exactly one of --video or --frames");
  if (job.poster.has_value() == job.aruco_area.has_value())
    throw std::invalid_argument("give exactly one target: --poster MAP or --aruco-area WxH");
  const vision::PinholeCamera camera = vision::LoadCamera(job.camera);
  std::unique_ptr<vision::CeilingTarget> target;
  if (job.poster) {
    target = std::make_unique<vision::CrossTarget>(vision::LoadPosterMap(*job.poster));
  } else {
    const auto [w, h] = ParseArea(*job.aruco_area);
    target = std::make_unique<vision::ArucoTarget>(w, h);
  }
  vision::TrocarTrackerOptions options;
  options.tracking_mode = job.tracking_mode;
  vision::TrocarTracker tracker(*target, camera, options);
  if (job.tools.has_value() != job.rig.has_value() || job.tools.has_value() != job.catalog.has_value())
    throw std::invalid_argument("instrument tracking needs all of --rig, --catalog and --tools");
  std::optional<ToolTracking> tools;
  if (job.tools) {
    const vision::Rig rig = vision::LoadRig(*job.rig);
    if (rig.camera.width != camera.width || rig.camera.height != camera.height)
      throw std::invalid_argument(job.rig->string() + ": its camera is not the size of " + job.camera.string());
    tools.emplace(rig, vision::LoadInstrumentCatalog(*job.catalog));
  }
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
        const vision::TrackedFrame tracked = tracker.Track(frame->image, frame->t_us);
        PoseRow row;
        row.frame = frame->index;
        row.t_us = frame->t_us;
        row.valid = tracked.pose.valid();
        row.room_from_camera = tracked.pose.room_from_camera;
        row.rms_px = tracked.pose.rms_px;
        row.points = tracked.pose.points;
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
