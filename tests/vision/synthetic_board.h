// A chessboard seen by a distorted pinhole camera, rendered by inverse mapping with supersampling, so that
// calibration tests can compare against intrinsics they chose themselves.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "vision/camera/camera_model.h"

namespace st::testing {

// Undistorted normalised rays of a grid of sub-pixel samples (s x s per pixel), computed once per camera.
struct RayGrid {
  int s = 2;
  std::vector<Eigen::Vector3d> rays;  // row-major over (v*s + j, u*s + i)
};

inline RayGrid MakeRayGrid(const vision::PinholeCamera& camera, int s) {
  RayGrid g;
  g.s = s;
  g.rays.resize(static_cast<std::size_t>(camera.width) * camera.height * s * s);
  std::size_t k = 0;
  for (int y = 0; y < camera.height * s; ++y)
    for (int x = 0; x < camera.width * s; ++x) {
      const Eigen::Vector2d px((x + 0.5) / s - 0.5, (y + 0.5) / s - 0.5);
      const Eigen::Vector2d n = camera.undistort_to_normalized(px);
      g.rays[k++] = Eigen::Vector3d(n.x(), n.y(), 1.0);
    }
  return g;
}

// Renders a board of squares_x x squares_y squares of square_mm, with one square of white margin, whose
// first inner corner is the board origin. camera_from_board maps board mm into the camera frame.
inline cv::Mat RenderChessboard(const vision::PinholeCamera& camera, const RayGrid& grid,
                                const Eigen::Isometry3d& camera_from_board, int squares_x, int squares_y,
                                double square_mm) {
  const Eigen::Isometry3d board_from_camera = camera_from_board.inverse();
  const Eigen::Vector3d origin = board_from_camera.translation();
  const Eigen::Matrix3d R = board_from_camera.linear();
  cv::Mat image(camera.height, camera.width, CV_8UC1);
  const int s = grid.s;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      int sum = 0;
      for (int j = 0; j < s; ++j)
        for (int i = 0; i < s; ++i) {
          const Eigen::Vector3d d = R * grid.rays[(static_cast<std::size_t>(v) * s + j) * camera.width * s + u * s + i];
          int value = 90;  // background wall
          if (d.z() * origin.z() < 0) {
            const double t = -origin.z() / d.z();
            const double bx = (origin.x() + t * d.x()) / square_mm + 1.0;  // in squares, from the board corner
            const double by = (origin.y() + t * d.y()) / square_mm + 1.0;
            if (bx >= -1 && by >= -1 && bx < squares_x + 1 && by < squares_y + 1) {
              value = 235;  // margin and white squares
              if (bx >= 0 && by >= 0 && bx < squares_x && by < squares_y &&
                  ((static_cast<int>(bx) + static_cast<int>(by)) % 2 == 0))
                value = 25;
            }
          }
          sum += value;
        }
      image.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(sum / (s * s));
    }
  }
  return image;
}

}  // namespace st::testing
