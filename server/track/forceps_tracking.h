// `smart-trocar track --forceps`: the articulated forceps tracker (vision/forceps) over laparoscope frames,
// one forceps CSV row per frame (server/io/forceps_csv.h), whose jaw opening `analyze --gripper` takes as
// the gripper signal (grasp counts and times).
// The part forest and the priors are trained at start-up on rendered frames of the renderer's grasper
// (fixed seeds, so every run is the same model, ~15 s for the default 120 frames): the detector knows that
// instrument's appearance at 640x480 and 70 degrees of view, and frames whose instrument looks much larger
// or smaller will be read less well.
// Thread-safety: a free function; runs on the calling thread.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <optional>

namespace st::server {

struct ForcepsTrackingJob {
  std::filesystem::path camera;                // camera file; frames must have its size
  std::optional<std::filesystem::path> video;  // exactly one of video / frames
  std::optional<std::filesystem::path> frames;
  double fps = 30.0;
  int training_frames = 120;     // rendered training frames of the part forest
  double jaw_length_mm = 12.0;   // the 3D jaw model of the opening (instrument catalogue)
  double shaft_diameter_mm = 5.0;
  std::filesystem::path out;     // forceps CSV
  std::ostream* log = nullptr;   // told when the training starts, once the inputs are checked
};

struct ForcepsTrackingSummary {
  long long frames = 0;
  long long found = 0;
};

// Throws std::invalid_argument with a one-line message for bad inputs (unreadable frame, frame size other
// than the camera's, bad options). The CSV is written to a temporary file and renamed, so a failed run
// leaves no partial output.
ForcepsTrackingSummary RunForcepsTracking(const ForcepsTrackingJob& job);

}  // namespace st::server
