// Renders laparoscope frames: tissue with vessels, fat, blood and wet specular highlights, smoke haze, and
// one to three instruments (a shaft with two jaws, as capsules) with known 3D pose, mono or as a stereo
// pair with a given baseline, with ground-truth tips, axes and masks.
//
// Scene frame: the left (or only) camera's frame at the scene's reference pose. The tissue is the plane
// through tissue_point with normal tissue_normal, textured in its own (e1, e2) basis. Each pixel's ray
// (precomputed through the camera model, as in the trocar renderer) is intersected with the plane and
// with every capsule (closest approach between the ray and the capsule's segment); edge coverage comes
// from that distance against the pixel's footprint, so silhouettes are anti-aliased.
//
// Thread-safety: a LaparoscopeRenderer is immutable after construction; Render() is const.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/render/imaging.h"
#include "vision/render/planar_texture.h"

namespace st::vision {

struct LaparoscopeInstrument {
  Eigen::Vector3d tip_in_scene = Eigen::Vector3d(0, 0, 70);       // midpoint of the jaw tips, mm
  Eigen::Vector3d axis_in_scene = Eigen::Vector3d(0.5, -0.3, -0.8);  // from the tip towards the shaft's entry (normalised on use)
  double shaft_radius_mm = 2.5;
  double jaw_length_mm = 12.0;
  double jaw_opening_rad = 0.35;  // full angle between the jaws
  double roll_rad = 0.0;          // plane of the jaws about the axis
  std::string Check() const;
};

struct LaparoscopeSceneOptions {
  Eigen::Vector3d tissue_point = Eigen::Vector3d(0, 0, 90);
  Eigen::Vector3d tissue_normal = Eigen::Vector3d(0.15, -0.2, -1.0);  // towards the camera
  double texture_mm = 260.0;       // side of the tissue texture
  double mm_per_texel = 0.25;
  int blood_patches = 4;
  std::uint64_t seed = 1;
  std::string Check() const;
};

// A smooth indentation of the tissue, as an instrument pressing on it makes: the surface moves away from
// the camera along the tissue normal by depth_mm exp(-r^2 / (2 radius_mm^2)), r the in-plane distance
// from the centre's foot on the plane. The texture stays attached to the tissue (it moves along the
// normal). Default depth 0: the flat plane, and frames identical to those without a dent.
struct TissueDent {
  Eigen::Vector3d centre_in_scene = Eigen::Vector3d(0, 0, 90);  // projected onto the tissue plane
  double depth_mm = 0.0;   // >= 0; 0 turns the dent off
  double radius_mm = 6.0;  // Gaussian sigma in the plane, mm; a grasper tip dents ~5-10 mm around it
  std::string Check() const;
};

struct LaparoscopeFrameSpec {
  Eigen::Isometry3d scene_from_camera = Eigen::Isometry3d::Identity();
  std::vector<LaparoscopeInstrument> instruments;  // 0..3
  double smoke = 0.0;         // haze density 0..1
  double specular = 1.0;      // strength of the wet highlights
  double haze_phase = 0.0;    // moves the smoke pattern between frames
  ImagingOptions imaging;
  TissueDent dent;            // off by default
};

struct LaparoscopeInstrumentTruth {
  Eigen::Vector3d tip_in_camera = Eigen::Vector3d::Zero();
  Eigen::Vector2d tip_px = Eigen::Vector2d::Zero();
  bool tip_in_image = false;
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d::Zero();  // unit, tip -> shaft
  Eigen::Vector2d axis_px0 = Eigen::Vector2d::Zero(), axis_px1 = Eigen::Vector2d::Zero();  // the axis at 15 and 60 mm from the tip
  int mask_pixels = 0;
};

struct LaparoscopeFrame {
  cv::Mat image;  // 8-bit BGR
  cv::Mat mask;   // CV_8U: 0 tissue, k+1 for instrument k
  // CV_32F ground-truth depth: z in this camera's frame (mm) of the surface each pixel's centre ray hits
  // first (the instrument where the mask says so, else the tissue); 0 where the ray hits nothing.
  cv::Mat depth_mm;
  std::vector<LaparoscopeInstrumentTruth> instruments;
};

struct StereoFrame {
  LaparoscopeFrame left, right;
  double baseline_mm = 0.0;  // right camera at +baseline along the left camera's x
};

class LaparoscopeRenderer {
 public:
  LaparoscopeRenderer(const PinholeCamera& camera, const LaparoscopeSceneOptions& scene);
  LaparoscopeFrame Render(const LaparoscopeFrameSpec& spec) const;
  // Both views of a rectified pair: the right camera is the left one moved by +baseline_mm along x.
  StereoFrame RenderStereo(const LaparoscopeFrameSpec& spec, double baseline_mm) const;
  const PinholeCamera& camera() const { return camera_; }

 private:
  PinholeCamera camera_;
  LaparoscopeSceneOptions scene_;
  Eigen::Vector3d e1_, e2_, normal_;
  PlanarTexture tissue_;
  cv::Mat wet_;    // CV_32F bump slope magnitude per texel, drives the highlights
  cv::Mat haze_;   // CV_32F low-frequency smoke density, image-sized x 2 for phase shifts
  std::vector<float> ray_x_, ray_y_, ray_dn_;
};

}  // namespace st::vision
