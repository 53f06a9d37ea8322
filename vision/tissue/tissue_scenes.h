// Rendered stereo laparoscope scenes for tissue depth and indentation, shared by the tests and by
// `smart-trocar eval prior-seg`: tissue at a working distance, a grasper whose tip hovers above a
// seeded tissue point or presses into it (the renderer's Gaussian dent, the tip at the dent's bottom),
// calibration frames of the bare tissue at known depths, and an optionally imperfect rig (the right
// camera toed in about y, which offsets every disparity, and tilted about x, which offsets the rows).
//
// Thread-safety: a TissueScenes is immutable after construction; its methods are const.
#pragma once
#include <cstdint>
#include <string>

#include "vision/render/laparoscope_renderer.h"
#include "vision/segmentation/shape_prior.h"

namespace st::vision {

struct TissueSceneOptions {
  int width = 640, height = 480;
  double horizontal_fov_deg = 70.0;
  double baseline_mm = 5.0;         // the stereo laparoscope
  double tissue_depth_mm = 100.0;   // the working distance, on the optical axis
  double toe_in_rad = 0.0;          // right camera rotated about its y axis
  double row_tilt_rad = 0.0;        // right camera rotated about its x axis
  double hover_mm = 3.0;            // tip above the tissue when not pressing
  double dent_radius_mm = 6.0;      // the dent a pressing grasper makes (Gaussian sigma)
  std::uint64_t seed = 3;
  std::string Check() const;
};

struct TissueFrame {
  StereoFrame pair;                 // left.depth_mm is the ground truth; left.mask the instrument
  InstrumentPrior instrument;       // the grasper's pose in the left camera frame
  double press_mm = 0;              // the dent's depth (0: hovering)
};

class TissueScenes {
 public:
  explicit TissueScenes(const TissueSceneOptions& options);  // throws std::invalid_argument
  // The grasper over tissue point `index` (seeded): hovering when press_mm = 0, else pressing that deep.
  // take: another exposure of the same scene (new sensor noise), for frame-to-frame comparisons.
  TissueFrame Contact(int index, double press_mm, int take = 0) const;
  // The bare tissue with the laparoscope advanced by advance_mm along its axis (negative: withdrawn).
  StereoFrame Calibration(double advance_mm, int index) const;
  const PinholeCamera& camera() const { return camera_; }
  const TissueSceneOptions& options() const { return options_; }

 private:
  StereoFrame RenderPair(LaparoscopeFrameSpec spec) const;
  TissueSceneOptions options_;
  PinholeCamera camera_;
  LaparoscopeRenderer renderer_;
};

}  // namespace st::vision
