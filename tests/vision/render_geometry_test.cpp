// The renderer's geometry is exact: a chessboard rendered through the trocar path, with the standard
// lens distortion, is found by OpenCV where the camera model projects it.
#include <catch2/catch.hpp>

#include <memory>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/geometry/ceiling_pose.h"
#include "vision/render/trocar_renderer.h"
#include "vision/rig/rig.h"

using namespace st::vision;

namespace {

constexpr int kInnerX = 9, kInnerY = 7;
constexpr double kSquareMm = 50.0, kMmPerTexel = 0.5, kMarginMm = 100.0;

// Board: (kInnerX + 1) x (kInnerY + 1) squares centred on the room origin, white margin around it.
PlanarTexture ChessboardTexture() {
  const double w = (kInnerX + 1) * kSquareMm + 2 * kMarginMm, h = (kInnerY + 1) * kSquareMm + 2 * kMarginMm;
  const int cols = static_cast<int>(w / kMmPerTexel), rows = static_cast<int>(h / kMmPerTexel);
  cv::Mat img(rows, cols, CV_8UC3, cv::Scalar(245, 245, 245));
  const Eigen::Vector2d top_left(-0.5 * w + 0.5 * kMmPerTexel, 0.5 * h - 0.5 * kMmPerTexel);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const double x = top_left.x() + u * kMmPerTexel + 0.5 * (kInnerX + 1) * kSquareMm;
      const double y = 0.5 * (kInnerY + 1) * kSquareMm - (top_left.y() - v * kMmPerTexel);
      if (x < 0 || y < 0 || x >= (kInnerX + 1) * kSquareMm || y >= (kInnerY + 1) * kSquareMm) continue;
      if ((static_cast<int>(x / kSquareMm) + static_cast<int>(y / kSquareMm)) % 2 == 0) img.at<cv::Vec3b>(v, u) = {20, 20, 20};
    }
  return PlanarTexture(img, top_left, kMmPerTexel);
}

}  // namespace

TEST_CASE("chessboard through the renderer: OpenCV corners within 0.1 px of the true projection", "[vision][render]") {
  CeilingClutterOptions plain;
  plain.clutter = false;
  plain.extent_mm = 3000;
  auto scene = std::make_shared<CeilingScene>(ChessboardTexture(), plain);
  const PinholeCamera camera = StandardTrocarCamera();
  REQUIRE(camera.distortion[0] == -0.22);
  const TrocarRenderer renderer(camera, scene);

  // Each pose looks at a point near the board centre from distance_mm along its optical axis.
  struct Pose {
    Eigen::Vector2d aim_mm;
    double distance_mm, yaw_deg, tilt_x_deg, tilt_y_deg;
  };
  const std::vector<Pose> poses{{{0, 0}, 750, 0, 0, 0},        {{30, -20}, 800, 25, 10, -5}, {{-40, 15}, 720, -70, -15, 12},
                                {{0, 40}, 900, 160, 20, 0},    {{50, 0}, 850, 95, -8, -18}};
  double sum = 0;
  int count = 0;
  for (const auto& p : poses) {
    Eigen::Isometry3d room_from_camera = LookingUpPose(Eigen::Vector3d::Zero(), p.yaw_deg * M_PI / 180, p.tilt_x_deg * M_PI / 180, p.tilt_y_deg * M_PI / 180);
    room_from_camera.translation() = Eigen::Vector3d(p.aim_mm.x(), p.aim_mm.y(), 0) - p.distance_mm * room_from_camera.linear().col(2);
    TrocarFrameSpec spec;
    spec.room_from_camera = room_from_camera;
    spec.imaging.vignetting = 0.25;
    const TrocarFrame frame = renderer.Render(spec);
    cv::Mat grey;
    cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    INFO("pose yaw " << p.yaw_deg << " tilt " << p.tilt_x_deg << ", " << p.tilt_y_deg);
    REQUIRE(cv::findChessboardCorners(grey, cv::Size(kInnerX, kInnerY), corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE));
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1), cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    // Ground truth: every inner corner projected through the camera model.
    std::vector<Eigen::Vector2d> truth;
    const Eigen::Isometry3d camera_from_room = room_from_camera.inverse();
    for (int j = 0; j < kInnerY; ++j)
      for (int i = 0; i < kInnerX; ++i) {
        const Eigen::Vector3d p_room(-0.5 * (kInnerX + 1) * kSquareMm + (i + 1) * kSquareMm, -0.5 * (kInnerY + 1) * kSquareMm + (j + 1) * kSquareMm, 0);
        truth.push_back(camera.project(camera_from_room * p_room));
      }
    double pose_sum = 0;
    for (const auto& c : corners) {
      double best = 1e9;
      for (const auto& t : truth) best = std::min(best, (t - Eigen::Vector2d(c.x, c.y)).norm());
      REQUIRE(best < 2.0);  // every detected corner is one of the board's
      pose_sum += best;
    }
    CHECK(pose_sum / corners.size() < 0.1);
    sum += pose_sum;
    count += static_cast<int>(corners.size());
  }
  const double mean_px = sum / count;
  WARN("chessboard corner mean error " << mean_px << " px over " << count << " corners");
  CHECK(mean_px < 0.1);
}
