// Camera calibration from photos of a chessboard or ChArUco board (Zhang's method as OpenCV implements
// it): detect the board's inner corners in every view, reject views that cannot serve, then estimate
// intrinsics and the five radial-tangential coefficients k1 k2 p1 p2 k3 by minimising the reprojection
// error over all views, sum_v sum_i || project(K, D, R_v X_i + t_v) - x_vi ||^2.
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vision/camera/calibration_board.h"
#include "vision/camera/camera_model.h"

namespace st::vision {

struct CalibrationOptions {
  // Fewest usable views to solve at all. Three views of a plane fix the five intrinsics of a pinhole
  // camera only barely; fewer is refused rather than returning an over-fitted result.
  int min_views = 3;
  // Fewest ChArUco corners for a view to count: below about 8 the per-view pose (6 unknowns) takes up
  // most of what the view could say about the intrinsics. A chessboard view needs all its corners.
  int min_corners = 8;
  // ChArUco markers needed around a corner to interpolate it (OpenCV's minMarkers).
  int min_markers_per_corner = 2;
  // Recover ChArUco markers the first pass missed from the board layout (cv::aruco::refineDetectedMarkers).
  // Off by default, as in OpenCV's calibration sample: the recovered markers carry less certain corners,
  // and on the real ChArUco photos of ../shared/data they pull fx about 0.7 % away from OpenCV's result.
  bool refine_markers = false;
  // Chessboard corner refinement half-window, pixels; OpenCV's sample uses 11 at 640x480.
  int subpixel_window = 11;
  std::string Check() const;
};

// What one photo gave.
struct BoardView {
  std::string name;     // file name or label, for messages
  bool usable = false;  // false: `reason` says why
  std::string reason;
  std::vector<cv::Point2f> image_points;  // pixels, distorted
  std::vector<cv::Point3f> board_points;  // board mm, z = 0
  double rms_px = 0.0;  // this view's RMS after calibration (usable views only)
};

// Finds the board in one image (grey or colour). Never throws for an image without a board: the view
// comes back with usable = false and the reason.
BoardView DetectBoard(const cv::Mat& image, const BoardSpec& board, const std::string& name,
                      const CalibrationOptions& options = {});

struct CalibrationResult {
  PinholeCamera camera;  // with avg_reprojection_error and per_view_errors of the usable views
  std::vector<BoardView> views;  // every view given, usable or not, in input order
  int usable_views = 0;
};

// Calibrates from detected views of one image size. Throws std::invalid_argument when fewer than
// options.min_views views are usable (the message lists why the others were rejected).
CalibrationResult Calibrate(std::vector<BoardView> views, cv::Size image_size, const CalibrationOptions& options = {});

}  // namespace st::vision
