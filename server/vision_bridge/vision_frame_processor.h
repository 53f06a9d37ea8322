// The vision pipeline behind the ingest seam (server/ingest/frame_processor.h): per frame, the poster's
// crosses give the trocar camera's room_from_camera (vision/trocar, tracked frame to frame), and the disc
// marker gives the instrument's code, insertion, tilt, roll and, with that pose, its tip in the room
// (vision/instrument via server/track/tool_tracking.h). One processor per port, built from the port's
// rig.json as the store keeps it.
//
// Where a stored rig's files live: a "vision folder" holds poster.json (and its PNG), instruments.json and
// the camera files the ports' rigs name (a relative "camera" in rig.json is taken from that folder).
//
// Thread-safety: a VisionFrameProcessor keeps per-stream tracking state and is used by one worker thread;
// VisionBridge is immutable after construction and its factory() may be called from any thread.
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "server/ingest/frame_processor.h"
#include "server/track/tool_tracking.h"
#include "vision/rig/instrument_catalog.h"
#include "vision/rig/rig.h"
#include "vision/trocar/cross_target.h"
#include "vision/trocar/trocar_tracker.h"

namespace st::server::vision_bridge {

class VisionFrameProcessor final : public ingest::FrameProcessor {
 public:
  // target is shared by every port of the service. Throws std::invalid_argument when the rig's camera is
  // unusable or the catalog is empty.
  // max_predicted_interval_us: frames further apart than this are found by full detection (see
  // VisionBridgeOptions).
  VisionFrameProcessor(std::shared_ptr<const vision::CeilingTarget> target, const vision::Rig& rig,
                       const vision::InstrumentCatalog& catalog, vision::TrocarTrackerOptions options = {},
                       std::int64_t max_predicted_interval_us = 100000);
  // A frame of another size than the rig's camera, or not 8-bit BGR, is an ordinary bad frame: empty output.
  ingest::FrameOutput process(const ingest::Frame& frame) override;

  const vision::Rig& rig() const { return rig_; }

 private:
  std::shared_ptr<const vision::CeilingTarget> target_;
  vision::Rig rig_;
  vision::TrocarTracker tracker_;
  ToolTracking tools_;
  std::int64_t max_predicted_interval_us_;
  std::optional<std::int64_t> last_t_us_;
};

struct VisionBridgeOptions {
  // Folder with poster.json, instruments.json and the rigs' camera files.
  std::filesystem::path folder;
  vision::TrocarTrackerOptions tracker;
  // Longest frame interval, us, across which the tracker's prediction (tracking mode) is used. Tracking
  // mode looks for each cross where the last frames' motion puts it; that holds between frames of a
  // camera running at its rate (33 ms at 30 Hz, 100 ms with two frames dropped), but from a low-rate or
  // stalled source (a 5 Hz upload, the demo's cameras) the trocar has moved too far and the crosses it
  // refines in place can be the wrong edges, a pose off by 5-15 mm that nothing flags. Beyond this the
  // frame is found by full detection (~3 ms instead of ~1.3 ms at 640x480).
  std::int64_t max_predicted_interval_us = 100000;
  std::string Check() const;
};

class VisionBridge {
 public:
  // Loads the poster map and the instrument catalog of the folder; throws std::invalid_argument naming the
  // file that is missing or wrong.
  explicit VisionBridge(VisionBridgeOptions options);
  // The same with a map and catalog already in memory (the demo designs its own); camera files are still
  // read from options.folder.
  VisionBridge(VisionBridgeOptions options, const vision::PosterMap& map, vision::InstrumentCatalog catalog);

  // The processor of one port from its stored rig.json; throws std::invalid_argument naming the port and
  // what is wrong with its rig.
  std::unique_ptr<VisionFrameProcessor> make(const std::string& port, const std::string& rig_json) const;
  // make() as the service's FrameProcessorFactory; the factory keeps the bridge alive.
  static ingest::FrameProcessorFactory Factory(std::shared_ptr<const VisionBridge> bridge);

  const vision::InstrumentCatalog& catalog() const { return catalog_; }
  const VisionBridgeOptions& options() const { return options_; }

 private:
  VisionBridgeOptions options_;
  std::shared_ptr<const vision::CeilingTarget> target_;
  vision::InstrumentCatalog catalog_;
};

// A processor's pose as the store keeps it (t_us is the worker's).
store::TrocarPose ToStoredPose(const vision::TrocarPose& pose);

}  // namespace st::server::vision_bridge
