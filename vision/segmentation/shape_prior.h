// The kinematic shape prior U: an instrument's known 3D pose in the laparoscope's frame (from the tracked
// trocars: the laparoscope's pose and the instrument tip in the room) drawn into the laparoscope image as
// a binary mask, with the shaft and the two jaws as capsules, the way the laparoscope renderer builds them.
//
// A capsule's image half-width at a point of depth z follows the pinhole similarity P = F W / D:
// half_width_px = fx radius_mm / z. Each capsule segment is clipped to the space in front of the camera
// and to a margin around the view (so the 400 mm shaft never projects to huge coordinates), cut into
// pieces short enough for lens distortion, and each piece filled as a trapezoid between two discs.
//
// Thread-safety: free functions on values; safe from several threads.
#pragma once
#include <Eigen/Core>
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"

namespace st::vision {

// Where the Smart-Trocar believes the instrument is, in the laparoscope camera frame.
struct InstrumentPrior {
  Eigen::Vector3d tip_in_camera = Eigen::Vector3d(0, 0, 80);        // midpoint of the jaw tips, mm
  Eigen::Vector3d axis_in_camera = Eigen::Vector3d(0.5, -0.3, -0.8);  // from the tip towards the handle (normalised on use)
  double shaft_diameter_mm = 5.0;   // from the instrument catalog
  double jaw_length_mm = 12.0;
  double jaw_opening_rad = 0.35;    // full angle between the jaws; 0 draws them closed
  // Plane of the jaws about the axis, from axis x camera z (the renderer's convention with the scene frame
  // at the camera).
  double roll_rad = 0.0;
  std::string Check() const;
};

struct ShapePriorOptions {
  // Shaft length drawn from the jaw joint, mm. 400 mm reaches beyond the view from any working distance.
  double shaft_length_mm = 400.0;
  // Jaw capsule radius as a fraction of the shaft radius; 0.45 is what the renderer and typical 5 mm
  // graspers have. 0 leaves the jaws out (a prior of the shaft alone).
  double jaw_radius_fraction = 0.45;
  // Nearest depth drawn, mm: the laparoscope's lens sees nothing sharply closer than this.
  double near_mm = 5.0;
  // Longest piece of a capsule between two projected points, px; keeps a distorted lens's curved image of
  // a straight shaft within a fraction of a pixel.
  double max_piece_px = 40.0;
  std::string Check() const;
};

// CV_8U of the camera's size: 255 inside the instrument's projection, 0 elsewhere. Throws
// std::invalid_argument for bad options or an invalid prior.
cv::Mat ProjectShapePrior(const PinholeCamera& camera, const InstrumentPrior& prior, const ShapePriorOptions& options);

}  // namespace st::vision
