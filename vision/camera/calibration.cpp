#include "vision/camera/calibration.h"

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace st::vision {

std::string CalibrationOptions::Check() const {
  if (min_views < 2) return "min_views must be at least 2";
  if (min_corners < 4) return "min_corners must be at least 4 (a homography needs four points)";
  if (min_markers_per_corner < 1 || min_markers_per_corner > 2) return "min_markers_per_corner must be 1 or 2";
  if (subpixel_window < 1) return "subpixel_window must be positive";
  return "";
}

namespace {

BoardView DetectChessboard(const cv::Mat& grey, const BoardSpec& board, BoardView view, const CalibrationOptions& o) {
  const cv::Size pattern(board.inner_corners_x(), board.inner_corners_y());
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, pattern, corners, flags)) {
    view.reason = "no complete " + std::to_string(pattern.width) + "x" + std::to_string(pattern.height) +
                  " chessboard corner grid found";
    return view;
  }
  // The window must not reach a neighbouring corner: limit it to a third of the smallest corner spacing.
  double spacing = 1e9;
  for (int y = 0; y < pattern.height; ++y)
    for (int x = 0; x + 1 < pattern.width; ++x) {
      const auto d = corners[y * pattern.width + x + 1] - corners[y * pattern.width + x];
      spacing = std::min(spacing, static_cast<double>(std::hypot(d.x, d.y)));
    }
  const int win = std::max(2, std::min(o.subpixel_window, static_cast<int>(spacing / 3)));
  cv::cornerSubPix(grey, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
  for (int y = 0; y < pattern.height; ++y)
    for (int x = 0; x < pattern.width; ++x)
      view.board_points.emplace_back(static_cast<float>(x * board.square_mm), static_cast<float>(y * board.square_mm), 0.f);
  view.image_points = std::move(corners);
  view.usable = true;
  return view;
}

BoardView DetectCharuco(const cv::Mat& grey, const BoardSpec& board, BoardView view, const CalibrationOptions& o) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(board.dictionary_id);
  const auto charuco = cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y, static_cast<float>(board.square_mm),
                                                       static_cast<float>(board.marker_mm), dictionary);
  const auto params = cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, dictionary, marker_corners, marker_ids, params, rejected);
  if (o.refine_markers) cv::aruco::refineDetectedMarkers(grey, charuco, marker_corners, marker_ids, rejected);
  if (marker_ids.empty()) {
    view.reason = "no " + board.dictionary + " markers found";
    return view;
  }
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, charuco, corners, ids, cv::noArray(),
                                       cv::noArray(), o.min_markers_per_corner);
  if (static_cast<int>(ids.size()) < o.min_corners) {
    view.reason = "only " + std::to_string(ids.size()) + " ChArUco corners found, need " + std::to_string(o.min_corners);
    return view;
  }
  for (std::size_t i = 0; i < ids.size(); ++i) view.board_points.push_back(charuco->chessboardCorners[ids[i]]);
  view.image_points = std::move(corners);
  view.usable = true;
  return view;
}

}  // namespace

BoardView DetectBoard(const cv::Mat& image, const BoardSpec& board, const std::string& name,
                      const CalibrationOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) throw std::invalid_argument(problem);
  BoardView view;
  view.name = name;
  if (image.empty()) {
    view.reason = "empty or unreadable image";
    return view;
  }
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return board.kind == BoardSpec::Kind::kChessboard ? DetectChessboard(grey, board, std::move(view), options)
                                                    : DetectCharuco(grey, board, std::move(view), options);
}

CalibrationResult Calibrate(std::vector<BoardView> views, cv::Size image_size, const CalibrationOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) throw std::invalid_argument(problem);
  if (image_size.width <= 0 || image_size.height <= 0) throw std::invalid_argument("image size must be positive");
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::string rejected;
  for (const auto& v : views) {
    if (v.usable) {
      object_points.push_back(v.board_points);
      image_points.push_back(v.image_points);
    } else {
      rejected += "; " + v.name + ": " + v.reason;
    }
  }
  const int usable = static_cast<int>(object_points.size());
  if (usable < options.min_views)
    throw std::invalid_argument("only " + std::to_string(usable) + " usable views of " + std::to_string(views.size()) +
                                ", need at least " + std::to_string(options.min_views) + rejected);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intrinsics, std_extrinsics, per_view;
  const double rms = cv::calibrateCamera(object_points, image_points, image_size, K, D, rvecs, tvecs, std_intrinsics,
                                         std_extrinsics, per_view, 0,
                                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
  CalibrationResult result;
  result.usable_views = usable;
  PinholeCamera& c = result.camera;
  c.width = image_size.width;
  c.height = image_size.height;
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  c.distortion_count = 5;
  for (int i = 0; i < 5; ++i) c.distortion[i] = D.at<double>(i);
  c.avg_reprojection_error = rms;
  int k = 0;
  for (auto& v : views) {
    if (!v.usable) continue;
    v.rms_px = per_view.at<double>(k++);
    c.per_view_errors.push_back(v.rms_px);
  }
  if (const std::string problem = c.Check(); !problem.empty())
    throw std::invalid_argument("calibration diverged: " + problem);
  result.views = std::move(views);
  return result;
}

}  // namespace st::vision
