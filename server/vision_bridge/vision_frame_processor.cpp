#include "server/vision_bridge/vision_frame_processor.h"

#include <stdexcept>

#include "vision/poster/poster_map.h"

namespace st::server::vision_bridge {

store::TrocarPose ToStoredPose(const vision::TrocarPose& pose) {
  store::TrocarPose out;
  const Eigen::Vector3d c = pose.room_from_camera.translation();
  const Eigen::Quaterniond q(pose.room_from_camera.linear());
  for (int i = 0; i < 3; ++i) out.position_mm[i] = c[i];
  out.quaternion_wxyz[0] = q.w();
  out.quaternion_wxyz[1] = q.x();
  out.quaternion_wxyz[2] = q.y();
  out.quaternion_wxyz[3] = q.z();
  out.rms_px = pose.rms_px;
  return out;
}

VisionFrameProcessor::VisionFrameProcessor(std::shared_ptr<const vision::CeilingTarget> target, const vision::Rig& rig,
                                           const vision::InstrumentCatalog& catalog, vision::TrocarTrackerOptions options,
                                           std::int64_t max_predicted_interval_us)
    : target_(std::move(target)),
      rig_(rig),
      tracker_((target_ ? *target_ : throw std::invalid_argument("VisionFrameProcessor needs a target")), rig.camera, options),
      tools_(rig, catalog),
      max_predicted_interval_us_(max_predicted_interval_us) {}

ingest::FrameOutput VisionFrameProcessor::process(const ingest::Frame& frame) {
  ingest::FrameOutput out;
  if (frame.image.type() != CV_8UC3 || frame.image.cols != rig_.camera.width || frame.image.rows != rig_.camera.height)
    return out;
  if (last_t_us_ && frame.t_us - *last_t_us_ > max_predicted_interval_us_) {
    tracker_.Reset();
    tools_.Reset();
  }
  last_t_us_ = frame.t_us;
  const vision::TrackedFrame tracked = tracker_.Track(frame.image, frame.t_us);
  std::optional<Eigen::Isometry3d> room_from_camera;
  if (tracked.pose.settled()) {
    out.pose = ToStoredPose(tracked.pose);
    room_from_camera = tracked.pose.room_from_camera;
  }
  // An empty port is a sample too: the timeline needs it to see a removal.
  out.sample = tools_.Row(frame.index, frame.t_us, frame.image, room_from_camera).sample;
  return out;
}

std::string VisionBridgeOptions::Check() const {
  if (folder.empty()) return "the vision folder is not set";
  if (max_predicted_interval_us < 0) return "max_predicted_interval_us must be >= 0";
  return tracker.Check();
}

namespace {

VisionBridgeOptions Checked(VisionBridgeOptions options) {
  if (const auto why = options.Check(); !why.empty()) throw std::invalid_argument("vision bridge: " + why);
  return options;
}

}  // namespace

VisionBridge::VisionBridge(VisionBridgeOptions options) : options_(Checked(std::move(options))) {
  target_ = std::make_shared<vision::CrossTarget>(vision::LoadPosterMap(options_.folder / "poster.json"));
  catalog_ = vision::LoadInstrumentCatalog(options_.folder / "instruments.json");
  if (catalog_.instruments.empty()) throw std::invalid_argument("vision bridge: the instrument catalog is empty");
}

VisionBridge::VisionBridge(VisionBridgeOptions options, const vision::PosterMap& map, vision::InstrumentCatalog catalog)
    : options_(Checked(std::move(options))),
      target_(std::make_shared<vision::CrossTarget>(map)),
      catalog_(std::move(catalog)) {
  if (catalog_.instruments.empty()) throw std::invalid_argument("vision bridge: the instrument catalog is empty");
}

std::unique_ptr<VisionFrameProcessor> VisionBridge::make(const std::string& port, const std::string& rig_json) const {
  const vision::Rig rig = vision::RigFromJson(rig_json, options_.folder, "rig of port " + port);
  if (rig.port != port)
    throw std::invalid_argument("rig of port " + port + ": it names port '" + rig.port + "'");
  return std::make_unique<VisionFrameProcessor>(target_, rig, catalog_, options_.tracker, options_.max_predicted_interval_us);
}

ingest::FrameProcessorFactory VisionBridge::Factory(std::shared_ptr<const VisionBridge> bridge) {
  if (!bridge) throw std::invalid_argument("VisionBridge::Factory needs a bridge");
  return [bridge](const std::string& port, const std::string& rig_json) -> std::unique_ptr<ingest::FrameProcessor> {
    return bridge->make(port, rig_json);
  };
}

}  // namespace st::server::vision_bridge
