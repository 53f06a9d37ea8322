// `smart-trocar track` for trocar cameras: frames in, one pose CSV row per frame out.
// Thread-safety: a free function; runs on the calling thread.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace st::server {

struct TrocarTrackingJob {
  std::filesystem::path camera;                 // camera file
  std::optional<std::filesystem::path> poster;  // poster.json (cross target)
  std::optional<std::string> aruco_area;        // "WxH" mm: the ArUco grid board designed for that area
  // "X,Y,W,H" px: the markerless mode (no poster): the rotation relative to the first frame from ceiling
  // features in that region, under the pivot constraint of the rig (so --rig is needed). The pose CSV
  // then holds the camera in the first frame's camera frame (mm), not in the room.
  std::optional<std::string> markerless_roi;
  std::optional<std::filesystem::path> video;   // exactly one of video / frames
  std::optional<std::filesystem::path> frames;
  double fps = 30.0;
  bool tracking_mode = true;
  std::filesystem::path out;  // pose CSV
  // Instruments: with tools, the disc marker of each frame is read into the tool CSV (DESIGN.md) using the
  // rig (port, trocar_from_camera) and the instrument catalog; all three or none.
  std::optional<std::filesystem::path> rig, catalog, tools;
};

struct TrocarTrackingSummary {
  long long frames = 0;
  long long valid = 0;
  long long instrument_frames = 0;  // frames with an instrument read (tools only)
};

// Throws std::invalid_argument with a one-line message for bad inputs (unreadable frame, frame size
// different from the camera file's, invalid map or region). The CSV is written to a temporary file and renamed,
// so a failed run leaves no partial output.
TrocarTrackingSummary RunTrocarTracking(const TrocarTrackingJob& job);

}  // namespace st::server
