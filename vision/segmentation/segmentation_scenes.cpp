#include "vision/segmentation/segmentation_scenes.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

LaparoscopeSceneOptions Tissue(const SegmentationSceneOptions& o) {
  LaparoscopeSceneOptions s;
  s.tissue_point = Eigen::Vector3d(0, 0, o.tissue_depth_mm);
  s.seed = o.seed;
  return s;
}

}  // namespace

std::string SegmentationSceneOptions::Check() const {
  if (width < 64 || height < 48) return "width and height must be at least 64 x 48";
  if (!(horizontal_fov_deg > 10 && horizontal_fov_deg < 150)) return "horizontal_fov_deg must be in (10, 150)";
  if (!(tip_depth_min_mm > 10 && tip_depth_max_mm >= tip_depth_min_mm)) return "tip depths must satisfy 10 < min <= max";
  if (!(tissue_depth_mm > tip_depth_max_mm + 10)) return "tissue_depth_mm must lie at least 10 mm behind the deepest tip";
  if (!(max_shift_px >= 0) || !(max_rotation_rad >= 0 && max_rotation_rad < 1)) return "displacements must be >= 0 (rotation < 1 rad)";
  if (!(max_smoke >= 0 && max_smoke <= 1)) return "max_smoke must be in [0, 1]";
  return "";
}

SegmentationScenes::SegmentationScenes(const SegmentationSceneOptions& options)
    : options_(options),
      camera_(PinholeCamera::FromFieldOfView(options.width, options.height, options.horizontal_fov_deg * kPi / 180.0)),
      renderer_(camera_, Tissue(options)) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("segmentation scenes: " + e);
}

SegmentationScene SegmentationScenes::Make(int index) const {
  std::mt19937_64 rng(options_.seed * 1000003ull + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double z = options_.tip_depth_min_mm + (options_.tip_depth_max_mm - options_.tip_depth_min_mm) * uni(rng);
  // The tip in the central 60 % of the view; the shaft leaves towards a random side, rising to the lens.
  const double u = camera_.cx + (uni(rng) - 0.5) * 0.6 * camera_.width, v = camera_.cy + (uni(rng) - 0.5) * 0.6 * camera_.height;
  const double yaw = 2 * kPi * uni(rng);
  SegmentationScene s;
  s.truth.tip_in_camera = Eigen::Vector3d((u - camera_.cx) * z / camera_.fx, (v - camera_.cy) * z / camera_.fy, z);
  s.truth.axis_in_camera = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -(0.2 + 0.4 * uni(rng))).normalized();
  s.truth.shaft_diameter_mm = 5.0;
  s.truth.jaw_length_mm = 12.0;
  s.truth.jaw_opening_rad = 0.6 * uni(rng);
  s.truth.roll_rad = 2 * kPi * uni(rng);

  s.shift_px = options_.max_shift_px * uni(rng);
  s.rotation_rad = options_.max_rotation_rad * (2 * uni(rng) - 1);
  const double dir = 2 * kPi * uni(rng);
  s.displaced = s.truth;
  s.displaced.tip_in_camera += Eigen::Vector3d(s.shift_px * std::cos(dir) * z / camera_.fx, s.shift_px * std::sin(dir) * z / camera_.fy, 0);
  s.displaced.axis_in_camera = Eigen::AngleAxisd(s.rotation_rad, s.truth.tip_in_camera.normalized()) * s.truth.axis_in_camera.normalized();

  LaparoscopeFrameSpec spec;
  LaparoscopeInstrument ins;
  ins.tip_in_scene = s.truth.tip_in_camera;
  ins.axis_in_scene = s.truth.axis_in_camera;
  ins.shaft_radius_mm = 0.5 * s.truth.shaft_diameter_mm;
  ins.jaw_length_mm = s.truth.jaw_length_mm;
  ins.jaw_opening_rad = s.truth.jaw_opening_rad;
  ins.roll_rad = s.truth.roll_rad;
  spec.instruments.push_back(ins);
  spec.smoke = options_.max_smoke * uni(rng);
  spec.haze_phase = 10 * uni(rng);
  spec.imaging.blur_sigma_px = 0.7;
  spec.imaging.noise_sigma = 3.0;
  spec.imaging.noise_seed = options_.seed * 7919ull + static_cast<std::uint64_t>(index);
  s.frame = renderer_.Render(spec);
  return s;
}

}  // namespace st::vision
