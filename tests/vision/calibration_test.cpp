// Calibration: rendered views of known intrinsics, the real ChArUco photos, and refusals.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "support.h"
#include "vision/camera/calibration.h"
#include "vision/synthetic_board.h"

using namespace st::vision;

TEST_CASE("board specs parse and refuse what they cannot mean", "[vision][calibration]") {
  const BoardSpec c = BoardSpec::Parse("charuco:5x7:40:20:DICT_6X6_250");
  CHECK(c.kind == BoardSpec::Kind::kCharuco);
  CHECK(c.squares_x == 5);
  CHECK(c.squares_y == 7);
  CHECK(c.square_mm == 40);
  CHECK(c.marker_mm == 20);
  CHECK(c.ToString() == "charuco:5x7:40:20:DICT_6X6_250");
  const BoardSpec b = BoardSpec::Parse("chessboard:9x6:25");
  CHECK(b.inner_corners_x() == 8);
  CHECK(b.inner_corners_y() == 5);
  CHECK_THROWS_WITH(BoardSpec::Parse("circles:4x11:20"), Catch::Contains("kind"));
  CHECK_THROWS_WITH(BoardSpec::Parse("chessboard:9by6:25"), Catch::Contains("size"));
  CHECK_THROWS_WITH(BoardSpec::Parse("chessboard:9x6:-1"), Catch::Contains("square size"));
  CHECK_THROWS_WITH(BoardSpec::Parse("charuco:5x7:40:50:DICT_6X6_250"), Catch::Contains("smaller"));
  CHECK_THROWS_WITH(BoardSpec::Parse("charuco:5x7:40:20:DICT_9X9"), Catch::Contains("dictionary"));
}

TEST_CASE("calibration on rendered views recovers the intrinsics", "[vision][calibration]") {
  PinholeCamera truth = PinholeCamera::FromFieldOfView(640, 480, 70.0 * M_PI / 180.0);
  truth.cx += 6.5;
  truth.cy -= 4.25;
  truth.distortion[0] = -0.22;
  truth.distortion[1] = 0.06;
  const auto grid = st::testing::MakeRayGrid(truth, 3);
  const BoardSpec board = BoardSpec::Parse("chessboard:9x6:30");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> tilt(-0.5, 0.5), shift(-60, 60), depth(380, 560), yaw(-0.3, 0.3);
  std::vector<BoardView> views;
  for (int i = 0; i < 12; ++i) {
    Eigen::Isometry3d camera_from_board = Eigen::Isometry3d::Identity();
    camera_from_board.linear() = (Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    // Centre the board (8x5 inner corners of 30 mm) on the optical axis, then shift.
    camera_from_board.translation() = Eigen::Vector3d(shift(rng), shift(rng), depth(rng)) -
                                      camera_from_board.linear() * Eigen::Vector3d(3.5 * 30, 2 * 30, 0);
    const cv::Mat image = st::testing::RenderChessboard(truth, grid, camera_from_board, 9, 6, 30.0);
    views.push_back(DetectBoard(image, board, "view" + std::to_string(i)));
  }
  const CalibrationResult result = Calibrate(views, {640, 480});
  CHECK(result.usable_views >= 10);
  const PinholeCamera& c = result.camera;
  INFO("fx " << c.fx << " vs " << truth.fx << ", rms " << *c.avg_reprojection_error);
  CHECK(std::abs(c.fx / truth.fx - 1) < 0.005);  // the bound
  CHECK(std::abs(c.fy / truth.fy - 1) < 0.005);
  CHECK(std::abs(c.cx - truth.cx) < 2.0);
  CHECK(std::abs(c.cy - truth.cy) < 2.0);
  CHECK(c.distortion[0] == Approx(-0.22).margin(0.02));
  CHECK(*c.avg_reprojection_error < 0.1);
}

TEST_CASE("calibration refuses too few usable views and says why", "[vision][calibration]") {
  const BoardSpec board = BoardSpec::Parse("chessboard:9x6:30");
  std::vector<BoardView> views;
  views.push_back(DetectBoard(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), board, "grey.png"));
  views.push_back(DetectBoard(cv::Mat(), board, "empty.png"));
  CHECK_FALSE(views[0].usable);
  CHECK(views[0].reason.find("chessboard") != std::string::npos);
  CHECK_FALSE(views[1].usable);
  CHECK_THROWS_WITH(Calibrate(views, {640, 480}), Catch::Contains("only 0 usable views") && Catch::Contains("grey.png"));
}

TEST_CASE("calibration on the real ChArUco photos matches OpenCV's tutorial camera", "[vision][calibration][data]") {
  const auto dir = st::testing::shared_data() / "opencv-aruco-photos";
  ST_SKIP_WITHOUT(dir / "calibration_charuco_5x7");
  const BoardSpec board = BoardSpec::Parse("charuco:5x7:40:20:DICT_6X6_250");
  std::vector<BoardView> views;
  for (int i = 0; i < 4; ++i) {
    const auto path = dir / "calibration_charuco_5x7" / ("img_0" + std::to_string(i) + ".jpg");
    views.push_back(DetectBoard(cv::imread(path.string()), board, path.filename().string()));
  }
  const CalibrationResult result = Calibrate(views, {640, 480});
  const PinholeCamera reference = LoadCamera(dir / "tutorial_camera_charuco.yml");
  const PinholeCamera& c = result.camera;
  INFO("rms " << *c.avg_reprojection_error << " fx " << c.fx << " fy " << c.fy << " cx " << c.cx << " cy " << c.cy);
  CHECK(result.usable_views == 4);
  CHECK(*c.avg_reprojection_error < 0.25);
  CHECK(std::abs(c.fx / reference.fx - 1) < 0.02);
  CHECK(std::abs(c.fy / reference.fy - 1) < 0.02);
  CHECK(std::abs(c.cx / reference.cx - 1) < 0.02);
  CHECK(std::abs(c.cy / reference.cy - 1) < 0.02);
}
