#include "vision/forceps/forceps_truth.h"

#include <cmath>
#include <stdexcept>

namespace st::vision {

ForcepsGeometry JawGeometry(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis, double jaw_length_mm, double opening_rad,
                            double roll_rad) {
  ForcepsGeometry g;
  g.axis = axis.normalized();
  Eigen::Vector3d side = g.axis.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-6) side = g.axis.cross(Eigen::Vector3d::UnitX());
  side.normalize();
  const Eigen::Vector3d jaw_dir = Eigen::AngleAxisd(roll_rad, g.axis) * side;
  g.joint = tip + jaw_length_mm * std::cos(0.5 * opening_rad) * g.axis;
  for (int k = 0; k < 2; ++k) g.jaw_tip[k] = tip + (k == 0 ? -1.0 : 1.0) * jaw_length_mm * std::sin(0.5 * opening_rad) * jaw_dir;
  return g;
}

std::string ForcepsTruthOptions::Check() const {
  if (!(shaft_point_jaw_lengths > 0.2 && shaft_point_jaw_lengths < 10)) return "shaft_point_jaw_lengths must be in (0.2, 10)";
  if (!(margin_px >= 0 && margin_px < 100)) return "margin_px must be in [0, 100)";
  return "";
}

ForcepsTruth ComputeForcepsTruth(const PinholeCamera& camera, const Eigen::Isometry3d& scene_from_camera,
                                 const LaparoscopeInstrument& instrument, const ForcepsTruthOptions& options) {
  if (auto e = instrument.Check(); !e.empty()) throw std::invalid_argument("forceps truth: instrument: " + e);
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps truth: " + e);
  // The scene frame is the renderer's; the geometry is rigid, so it is built there and moved to the camera.
  const ForcepsGeometry g = JawGeometry(instrument.tip_in_scene, instrument.axis_in_scene, instrument.jaw_length_mm,
                                        instrument.jaw_opening_rad, instrument.roll_rad);
  const Eigen::Isometry3d camera_from_scene = scene_from_camera.inverse();
  ForcepsTruth t;
  t.opening_rad = instrument.jaw_opening_rad;
  t.jaw_length_mm = instrument.jaw_length_mm;
  t.joint_in_camera = camera_from_scene * g.joint;
  t.shaft_point_in_camera = camera_from_scene * (g.joint + options.shaft_point_jaw_lengths * instrument.jaw_length_mm * g.axis);
  const Eigen::Vector3d tips[2] = {camera_from_scene * g.jaw_tip[0], camera_from_scene * g.jaw_tip[1]};
  t.in_front = t.joint_in_camera.z() > 1 && t.shaft_point_in_camera.z() > 1 && tips[0].z() > 1 && tips[1].z() > 1;
  if (!t.in_front) return t;
  t.joint_px = camera.project(t.joint_in_camera);
  t.shaft_point_px = camera.project(t.shaft_point_in_camera);
  Eigen::Vector2d tip_px[2] = {camera.project(tips[0]), camera.project(tips[1])};
  const Eigen::Vector2d d = t.joint_px - t.shaft_point_px;
  auto cross = [&](const Eigen::Vector2d& p) { return d.x() * (p.y() - t.joint_px.y()) - d.y() * (p.x() - t.joint_px.x()); };
  const int left = cross(tip_px[0]) <= cross(tip_px[1]) ? 0 : 1;
  t.left_tip_px = tip_px[left];
  t.right_tip_px = tip_px[1 - left];
  t.left_tip_in_camera = tips[left];
  t.right_tip_in_camera = tips[1 - left];
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= options.margin_px && p.y() >= options.margin_px && p.x() <= camera.width - 1 - options.margin_px &&
           p.y() <= camera.height - 1 - options.margin_px;
  };
  const bool in[4] = {inside(t.left_tip_px), inside(t.right_tip_px), inside(t.joint_px), inside(t.shaft_point_px)};
  t.all_in_image = in[0] && in[1] && in[2] && in[3];
  t.any_in_image = in[0] || in[1] || in[2] || in[3];
  return t;
}

}  // namespace st::vision
