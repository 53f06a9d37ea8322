// Rendered laparoscope scenes for the kinematic-prior segmentation, shared by its tests and by
// `smart-trocar eval prior-seg` / `bench prior-seg`: one grasper at a seeded random pose in front of
// textured tissue, with the ground-truth mask, the true prior and a prior displaced the way a trocar
// chain's error displaces it (the tip moved parallel to the image by up to max_shift_px and the axis
// turned about the tip's line of sight by up to max_rotation_rad).
//
// Thread-safety: a SegmentationScenes is immutable after construction; Make() is const.
#pragma once
#include <cstdint>
#include <string>

#include "vision/render/laparoscope_renderer.h"
#include "vision/segmentation/shape_prior.h"

namespace st::vision {

struct SegmentationSceneOptions {
  int width = 640, height = 480;  // the frame size
  double horizontal_fov_deg = 70.0;  // a typical 0-degree laparoscope
  double tip_depth_min_mm = 60.0, tip_depth_max_mm = 120.0;  // working distances
  double tissue_depth_mm = 150.0;  // the tissue plane's distance on the optical axis
  double max_shift_px = 20.0;      // the displacement of the prior
  double max_rotation_rad = 0.17453292519943295;  // and its 10 degrees
  double max_smoke = 0.15;         // haze from cautery, 0..1
  std::uint64_t seed = 1;
  std::string Check() const;
};

struct SegmentationScene {
  LaparoscopeFrame frame;          // image, mask (1 on the instrument), truth
  InstrumentPrior truth;           // the pose the frame was rendered with
  InstrumentPrior displaced;       // what the prior says
  double shift_px = 0, rotation_rad = 0;  // the displacement applied
};

class SegmentationScenes {
 public:
  explicit SegmentationScenes(const SegmentationSceneOptions& options);  // throws std::invalid_argument
  SegmentationScene Make(int index) const;  // deterministic in (seed, index)
  const PinholeCamera& camera() const { return camera_; }

 private:
  SegmentationSceneOptions options_;
  PinholeCamera camera_;
  LaparoscopeRenderer renderer_;
};

}  // namespace st::vision
