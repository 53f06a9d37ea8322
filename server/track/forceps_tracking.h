// `smart-trocar track --forceps`: the articulated forceps tracker (vision/forceps) over laparoscope frames,
// one forceps CSV row per frame (server/io/forceps_csv.h), whose jaw opening `analyze --gripper` takes as
// the gripper signal (grasp counts and times).
// The part forest and the priors are trained at start-up on rendered frames (fixed seeds, so every run is
// the same model, ~25 s for the default 120 frames), by default of randomised instruments (jaw length,
// radii, clevis, steel and shaft levels, video blur and noise: forceps_model.h), so that the detector carries
// over to instruments other than the renderer's grasper; it knows them at 640x480 and 70 degrees of view,
// and frames whose instrument looks much larger or smaller will be read less well. The tracker is given
// the instrument's geometry (instrument_geometry.h), as the catalogue states it.
// Thread-safety: a free function; runs on the calling thread.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "vision/forceps/forceps_model.h"
#include "vision/forceps/instrument_geometry.h"

namespace st::server {

struct ForcepsTrackingJob {
  std::filesystem::path camera;                // camera file; frames must have its size
  std::optional<std::filesystem::path> video;  // exactly one of video / frames
  std::optional<std::filesystem::path> frames;
  double fps = 30.0;
  // The detector's training: rendered frames (at least 20), randomised instruments or the toy grasper, the
  // HOG's channel (forceps_model.h).
  vision::ForcepsTrainingOptions training;
  // The instrument: jaw length, shaft radius, clevis, jaw radii (the 3D jaw model, the tip refinement's and
  // the shaft's stations' geometry).
  vision::ForcepsInstrumentGeometry instrument;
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
