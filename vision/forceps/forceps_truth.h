// Ground truth of the forceps parts (left and right jaw tips, joint, a shaft point, jaw opening) of one
// instrument of the laparoscope renderer, in 3D (camera frame, mm) and in the image (px). The jaw geometry
// reproduces vision/render/laparoscope_renderer.cpp exactly: with a the unit axis (tip -> shaft), side =
// a x z (or a x x when a is along z), jaw_dir = R(roll about a) side, L the jaw length, t the opening,
//   joint = tip + L cos(t/2) a,   jaw tip (k = -1, +1) = tip + k L sin(t/2) jaw_dir,
// so each jaw is a segment of length L from the joint. "Left" and "right" are image sides: looking from
// the shaft point towards the joint on screen (y down), the left tip lies on the left (a negative cross
// product); the estimator labels its tips the same way.
// Thread-safety: plain values and free functions; safe from any thread.
#pragma once
#include <Eigen/Geometry>
#include <string>

#include "vision/camera/camera_model.h"
#include "vision/render/laparoscope_renderer.h"

namespace st::vision {

// The 3D jaw geometry of the renderer's instrument model, in the frame of tip and axis.
struct ForcepsGeometry {
  Eigen::Vector3d joint = Eigen::Vector3d::Zero();
  Eigen::Vector3d jaw_tip[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // k = -1, +1
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                                    // unit, tip -> shaft
};
ForcepsGeometry JawGeometry(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis, double jaw_length_mm, double opening_rad,
                            double roll_rad);

struct ForcepsTruthOptions {
  // Distance of the shaft point from the joint along the axis, in jaw lengths: far enough to give the
  // shaft direction, near enough to stay inside a region of interest around the joint.
  double shaft_point_jaw_lengths = 1.5;
  // A part counts as visible when it projects at least this far inside the image, px: the part detector
  // centres 50 px patches on it.
  double margin_px = 8.0;
  std::string Check() const;
};

struct ForcepsTruth {
  Eigen::Vector3d left_tip_in_camera = Eigen::Vector3d::Zero(), right_tip_in_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_in_camera = Eigen::Vector3d::Zero(), shaft_point_in_camera = Eigen::Vector3d::Zero();
  Eigen::Vector2d left_tip_px = Eigen::Vector2d::Zero(), right_tip_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d joint_px = Eigen::Vector2d::Zero(), shaft_point_px = Eigen::Vector2d::Zero();
  double opening_rad = 0.0;     // full angle between the jaws
  double jaw_length_mm = 0.0;
  bool in_front = false;        // every part at z > 1 mm
  bool all_in_image = false;    // every part projects inside the image by margin_px
  bool any_in_image = false;    // at least one part does
};

// Truth of `instrument` seen by `camera` at scene_from_camera (the renderer's frame spec pose). Throws
// std::invalid_argument when the instrument or the options fail their Check().
ForcepsTruth ComputeForcepsTruth(const PinholeCamera& camera, const Eigen::Isometry3d& scene_from_camera,
                                 const LaparoscopeInstrument& instrument, const ForcepsTruthOptions& options = {});

}  // namespace st::vision
