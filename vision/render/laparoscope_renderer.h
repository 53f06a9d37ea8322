// Renders laparoscope frames: tissue with vessels, fat, blood and wet specular highlights, smoke haze, and
// one to three instruments (a shaft, an optional steel clevis and two jaws, as capsules whose radius may
// taper along their segment) with known 3D pose and an appearance, mono or as a stereo pair with a given
// baseline, with ground-truth tips, axes and masks.
//
// Scene frame: the left (or only) camera's frame at the scene's reference pose. The tissue is the plane
// through tissue_point with normal tissue_normal, textured in its own (e1, e2) basis. Each pixel's ray
// (precomputed through the camera model, as in the trocar renderer) is intersected with the plane and
// with every capsule (closest approach between the ray and the capsule's segment); edge coverage comes
// from that distance against the local radius and the pixel's footprint, so silhouettes are anti-aliased.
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

// How an instrument looks: the default is the renderer's toy grasper (black-coated shaft ending at the
// jaws' joint, steel jaws of constant radius), whose frames every figure of the project was measured on;
// the other values let the detector be trained and tested on instruments that look otherwise (a real
// Maryland dissector: dark blue-grey shaft, a steel clevis tapering to the jaws' pivot, slim jaws tapering
// to their tips). Levels are 8-bit grey before the light's fall-off and the surface's facing: a part shows
// level x (0.35 + 0.65 cos) x light, light up to 1.5 at working distance, plus a highlight of
// 200 x specular x cos^30 (cos: between the surface normal and the ray, the light being at the lens).
struct InstrumentAppearance {
  // Shaft: black-coated 45 (real shafts are dark grey to blue-grey, 40-70); tint multiplies (B, G, R),
  // 1.02 blue the cool cast of a black coating under a xenon light; specular 0.6 of steel's, a matt coating.
  double shaft_level = 45.0;
  Eigen::Vector3d shaft_tint_bgr = Eigen::Vector3d(1.02, 1.0, 1.0);
  double shaft_specular = 0.6;
  // Clevis: the steel section between the shaft's end and the jaws' pivot (the joint), mm along the axis;
  // 0, the toy grasper's shaft running to the joint, turns it off. Radii are shares of the shaft radius at
  // its shaft end and at the joint (a real clevis narrows from ~0.9 to ~0.6 of the shaft).
  double clevis_length_mm = 0.0;
  double clevis_radius_at_shaft = 0.9, clevis_radius_at_joint = 0.6;
  double clevis_level = 150.0;
  // Jaws: radius as a share of the shaft radius at the joint and at the tip, linear in between (the toy's
  // 0.45 all along; a dissector's jaws taper to ~0.15 at the tip); steel level and specular strength.
  double jaw_radius_at_joint = 0.45, jaw_radius_at_tip = 0.45;
  double jaw_level = 150.0;
  double jaw_specular = 1.0;
  // Steel tint (clevis and jaws), (B, G, R): the same cool cast as the shaft's.
  Eigen::Vector3d steel_tint_bgr = Eigen::Vector3d(1.02, 1.0, 1.0);
  std::string Check() const;
};

// The toy grasper every rendered figure was measured with (the default appearance).
InstrumentAppearance ToyGrasperAppearance();
// A Maryland-type dissector as in the real sequence's frames (data/lap-tool-tracking): blue-grey shaft, an
// 8 mm steel clevis, slim jaws tapering to a third of their width at the joint, dull steel tinted by the
// tissue it mirrors.
InstrumentAppearance MarylandDissectorAppearance();

struct LaparoscopeInstrument {
  Eigen::Vector3d tip_in_scene = Eigen::Vector3d(0, 0, 70);       // midpoint of the jaw tips, mm
  Eigen::Vector3d axis_in_scene = Eigen::Vector3d(0.5, -0.3, -0.8);  // from the tip towards the shaft's entry (normalised on use)
  double shaft_radius_mm = 2.5;
  double jaw_length_mm = 12.0;
  double jaw_opening_rad = 0.35;  // full angle between the jaws
  double roll_rad = 0.0;          // plane of the jaws about the axis
  InstrumentAppearance appearance;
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
