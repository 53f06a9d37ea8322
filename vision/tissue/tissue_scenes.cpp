#include "vision/tissue/tissue_scenes.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

LaparoscopeSceneOptions Tissue(const TissueSceneOptions& o) {
  LaparoscopeSceneOptions s;
  s.tissue_point = Eigen::Vector3d(0, 0, o.tissue_depth_mm);
  s.seed = o.seed;
  return s;
}

}  // namespace

std::string TissueSceneOptions::Check() const {
  if (width < 64 || height < 48) return "width and height must be at least 64 x 48";
  if (!(horizontal_fov_deg > 10 && horizontal_fov_deg < 150)) return "horizontal_fov_deg must be in (10, 150)";
  if (!(baseline_mm > 0 && baseline_mm < 50)) return "baseline_mm must be in (0, 50)";
  if (!(tissue_depth_mm > 20)) return "tissue_depth_mm must be > 20";
  if (!(std::abs(toe_in_rad) < 0.05 && std::abs(row_tilt_rad) < 0.05)) return "toe_in_rad and row_tilt_rad must be below 0.05 rad";
  if (!(hover_mm >= 0 && hover_mm < 50) || !(dent_radius_mm > 0.5 && dent_radius_mm < 100)) return "hover_mm in [0, 50) and dent_radius_mm in (0.5, 100) expected";
  return "";
}

TissueScenes::TissueScenes(const TissueSceneOptions& options)
    : options_(options),
      camera_(PinholeCamera::FromFieldOfView(options.width, options.height, options.horizontal_fov_deg * kPi / 180.0)),
      renderer_(camera_, Tissue(options)) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("tissue scenes: " + e);
}

StereoFrame TissueScenes::RenderPair(LaparoscopeFrameSpec spec) const {
  spec.imaging.blur_sigma_px = 0.7;
  spec.imaging.noise_sigma = 3.0;
  StereoFrame out;
  out.baseline_mm = options_.baseline_mm;
  out.left = renderer_.Render(spec);
  Eigen::Isometry3d left_from_right = Eigen::Isometry3d::Identity();
  left_from_right.translation() = Eigen::Vector3d(options_.baseline_mm, 0, 0);
  left_from_right.linear() = (Eigen::AngleAxisd(options_.toe_in_rad, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(options_.row_tilt_rad, Eigen::Vector3d::UnitX())).toRotationMatrix();
  LaparoscopeFrameSpec right = spec;
  right.scene_from_camera = spec.scene_from_camera * left_from_right;
  right.imaging.noise_seed = spec.imaging.noise_seed + 7919;
  out.right = renderer_.Render(right);
  return out;
}

TissueFrame TissueScenes::Contact(int index, double press_mm, int take) const {
  if (!(press_mm >= 0 && press_mm < 20)) throw std::invalid_argument("tissue scenes: press_mm must be in [0, 20)");
  std::mt19937_64 rng(options_.seed * 2654435761ull + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  // A tissue point seen in the central half of the view.
  const double u = camera_.cx + (uni(rng) - 0.5) * 0.5 * camera_.width, v = camera_.cy + (uni(rng) - 0.5) * 0.5 * camera_.height;
  const Eigen::Vector3d ray((u - camera_.cx) / camera_.fx, (v - camera_.cy) / camera_.fy, 1.0);
  const LaparoscopeSceneOptions tissue = Tissue(options_);
  const Eigen::Vector3d n = tissue.tissue_normal.normalized();  // towards the camera
  const Eigen::Vector3d on_tissue = ray * (n.dot(tissue.tissue_point) / n.dot(ray));
  const double yaw = 2 * kPi * uni(rng);
  TissueFrame f;
  f.press_mm = press_mm;
  f.instrument.tip_in_camera = press_mm > 0 ? Eigen::Vector3d(on_tissue - press_mm * n) : Eigen::Vector3d(on_tissue + options_.hover_mm * n);
  // The shaft rises steeply towards the lens, as a grasper pressing down does.
  f.instrument.axis_in_camera = Eigen::Vector3d(0.6 * std::cos(yaw), 0.6 * std::sin(yaw), -1.0).normalized();
  f.instrument.jaw_opening_rad = 0.3 * uni(rng);
  f.instrument.roll_rad = 2 * kPi * uni(rng);
  LaparoscopeFrameSpec spec;
  LaparoscopeInstrument ins;
  ins.tip_in_scene = f.instrument.tip_in_camera;
  ins.axis_in_scene = f.instrument.axis_in_camera;
  ins.shaft_radius_mm = 0.5 * f.instrument.shaft_diameter_mm;
  ins.jaw_length_mm = f.instrument.jaw_length_mm;
  ins.jaw_opening_rad = f.instrument.jaw_opening_rad;
  ins.roll_rad = f.instrument.roll_rad;
  spec.instruments.push_back(ins);
  spec.dent.centre_in_scene = on_tissue;
  spec.dent.depth_mm = press_mm;
  spec.dent.radius_mm = options_.dent_radius_mm;
  spec.imaging.noise_seed = options_.seed * 104729ull + static_cast<std::uint64_t>(index) * 1000 + static_cast<std::uint64_t>(take) * 2 + (press_mm > 0 ? 1 : 0);
  f.pair = RenderPair(spec);
  return f;
}

StereoFrame TissueScenes::Calibration(double advance_mm, int index) const {
  if (!(std::abs(advance_mm) < 0.8 * options_.tissue_depth_mm)) throw std::invalid_argument("tissue scenes: the calibration advance must stay in front of the tissue");
  LaparoscopeFrameSpec spec;
  spec.scene_from_camera.translation() = Eigen::Vector3d(0, 0, advance_mm);
  spec.imaging.noise_seed = options_.seed * 15485863ull + static_cast<std::uint64_t>(index);
  return RenderPair(spec);
}

}  // namespace st::vision
