// Drawn scenes for tests and benchmarks of the endoscope trackers: a tissue-coloured background and
// cylindrical shafts projected exactly by an ideal pinhole camera (the silhouette of a cylinder is the
// pair of lines where the planes through the camera centre touch it, see shaft_pose_3d.h), so that the
// trackers' 2D and 3D answers can be compared with known geometry. This is not the scene renderer (no
// lighting or shading model); it draws what the trackers' geometry assumes.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/endoscope/instrument_track.h"

namespace st::vision {

struct DrawnShaft {
  Eigen::Vector3d tip_in_camera_mm = Eigen::Vector3d(0, 0, 100);
  Eigen::Vector3d dir_to_handle = Eigen::Vector3d(1, 0, 0);  // need not be unit
  double radius_mm = 2.5;
  double length_mm = 300;
  cv::Scalar bgr = cv::Scalar(70, 70, 70);
};

// Smooth red-orange tissue with blotches and mild noise, reproducible from the seed.
cv::Mat DrawTissueBackground(cv::Size size, uint64_t seed);

// The silhouette lines of a shaft (from tip towards handle) in an ideal camera (distortion ignored);
// false when the shaft is seen end-on or crosses the camera plane.
bool ShaftSilhouette(const PinholeCamera& camera, const DrawnShaft& shaft, std::array<ImageLine, 2>& borders);

// Fills the shaft's silhouette, tip cap as a straight edge, anti-aliased. Returns the projected tip
// (the axis end) in pixels.
Eigen::Vector2d DrawShaft(cv::Mat& bgr, const PinholeCamera& camera, const DrawnShaft& shaft);

}  // namespace st::vision
