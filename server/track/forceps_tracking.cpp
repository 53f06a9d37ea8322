#include "server/track/forceps_tracking.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "server/io/forceps_csv.h"
#include "server/io/frame_source.h"
#include "vision/camera/camera_model.h"
#include "vision/forceps/forceps_model.h"
#include "vision/forceps/forceps_tracker.h"

namespace st::server {

ForcepsTrackingSummary RunForcepsTracking(const ForcepsTrackingJob& job) {
  if (job.video.has_value() == job.frames.has_value()) throw std::invalid_argument("give exactly one of --video FILE and --frames DIR");
  if (!(job.fps > 0)) throw std::invalid_argument("--fps must be positive");
  if (job.training.frames < 20) throw std::invalid_argument("--training-frames must be at least 20");
  if (auto why = job.training.Check(); !why.empty()) throw std::invalid_argument("forceps training: " + why);
  if (auto why = job.instrument.Check(); !why.empty()) throw std::invalid_argument("forceps instrument: " + why);
  vision::ForcepsTrackerOptions options;
  options.camera = vision::LoadCamera(job.camera);
  vision::SetForcepsInstrument(options, job.instrument);
  if (auto why = options.Check(); !why.empty()) throw std::invalid_argument("forceps tracking: " + why);
  // Open the input before the training, so that a wrong path fails at once.
  auto source = job.video ? FrameSource::Video(*job.video, job.fps) : FrameSource::Folder(*job.frames, job.fps);
  if (job.log)
    *job.log << "training the forceps detector on " << job.training.frames << (job.training.randomise_instrument ? " randomised" : " toy grasper")
             << " rendered frames" << std::endl;
  auto model = std::make_shared<const vision::ForcepsModel>(vision::TrainForcepsModel(job.training));
  vision::ForcepsTracker tracker(model, options);
  const std::filesystem::path tmp = job.out.string() + ".tmp";
  ForcepsTrackingSummary summary;
  try {
    std::ofstream out(tmp);
    if (!out) throw std::invalid_argument("cannot write " + tmp.string());
    out << kForcepsCsvHeader << "\n";
    for (; auto frame = source->Next(); ++summary.frames) {
      if (frame->image.cols != options.camera.width || frame->image.rows != options.camera.height)
        throw std::invalid_argument(frame->name + " is " + std::to_string(frame->image.cols) + "x" + std::to_string(frame->image.rows) +
                                    " but the camera is " + std::to_string(options.camera.width) + "x" + std::to_string(options.camera.height));
      const vision::ForcepsPose pose = tracker.track(frame->image);
      ForcepsRow row;
      row.frame = frame->index;
      row.t_us = frame->t_us;
      row.found = pose.status == vision::ForcepsStatus::kOk;
      if (row.found) {
        ++summary.found;
        row.left_px = pose.parts.left, row.right_px = pose.parts.right, row.joint_px = pose.parts.joint;
        row.shaft_angle_deg = pose.shaft_angle_rad * 180.0 / M_PI;
        row.opening_deg = pose.opening_rad * 180.0 / M_PI;
        row.confidence = pose.confidence;
      }
      WriteForcepsCsvRow(out, row);
    }
    out.close();
    if (!out) throw std::runtime_error("failed writing " + tmp.string());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::filesystem::rename(tmp, job.out);
  return summary;
}

}  // namespace st::server
