#include "vision/trocar/aruco_target.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vision/camera/calibration_board.h"

namespace st::vision {

std::string ArucoBoardOptions::Check() const {
  if (ArucoDictionaryId(dictionary) < 0) return "unknown ArUco dictionary '" + dictionary + "'";
  if (!(marker_mm > 0)) return "marker_mm must be positive";
  if (!(separation_mm >= 0)) return "separation_mm must not be negative";
  return "";
}

std::string ArucoDetectorOptions::Check() const { return pose.Check(); }

ArucoTarget::ArucoTarget(double area_width_mm, double area_height_mm, ArucoBoardOptions board,
                         ArucoDetectorOptions detector)
    : board_(std::move(board)), detector_(std::move(detector)) {
  if (const std::string p = board_.Check(); !p.empty()) throw std::invalid_argument("ArUco board: " + p);
  if (const std::string p = detector_.Check(); !p.empty()) throw std::invalid_argument("ArUco detector: " + p);
  const double pitch = board_.marker_mm + board_.separation_mm;
  const int nx = static_cast<int>(std::floor((area_width_mm + board_.separation_mm) / pitch));
  const int ny = static_cast<int>(std::floor((area_height_mm + board_.separation_mm) / pitch));
  dictionary_ = cv::aruco::getPredefinedDictionary(ArucoDictionaryId(board_.dictionary));
  if (nx < 2 || ny < 2)
    throw std::invalid_argument("ArUco board: a " + std::to_string(area_width_mm) + " x " + std::to_string(area_height_mm) +
                                " mm area holds fewer than 2x2 markers");
  if (nx * ny > dictionary_->bytesList.rows)
    throw std::invalid_argument("ArUco board: " + std::to_string(nx * ny) + " markers exceed dictionary " + board_.dictionary);
  width_mm_ = nx * pitch - board_.separation_mm;
  height_mm_ = ny * pitch - board_.separation_mm;
  const double left = -0.5 * width_mm_, top = 0.5 * height_mm_;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      ArucoMarkerPlacement m;
      m.id = row * nx + col;
      const double x0 = left + col * pitch, y0 = top - row * pitch, s = board_.marker_mm;
      m.corners_in_room = {Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x0 + s, y0, 0), Eigen::Vector3d(x0 + s, y0 - s, 0),
                           Eigen::Vector3d(x0, y0 - s, 0)};
      index_by_id_[m.id] = markers_.size();
      markers_.push_back(m);
    }
  parameters_ = cv::aruco::DetectorParameters::create();
  parameters_->cornerRefinementMethod = detector_.subpixel_corners ? cv::aruco::CORNER_REFINE_SUBPIX : cv::aruco::CORNER_REFINE_NONE;
}

cv::Mat ArucoTarget::DrawArt(double px_per_mm, Eigen::Vector2d* top_left_mm) const {
  if (!(px_per_mm > 0)) throw std::invalid_argument("px_per_mm must be positive");
  // One marker width of white margin all round: the detector needs the quiet zone.
  const double margin_mm = board_.marker_mm * 0.5;
  const int w = static_cast<int>(std::lround((width_mm_ + 2 * margin_mm) * px_per_mm));
  const int h = static_cast<int>(std::lround((height_mm_ + 2 * margin_mm) * px_per_mm));
  cv::Mat art(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double left = -0.5 * width_mm_ - margin_mm, top = 0.5 * height_mm_ + margin_mm;
  // Pixel centres: pixel u covers [left + u/ppm, left + (u+1)/ppm); its centre is half a pixel in.
  if (top_left_mm) *top_left_mm = Eigen::Vector2d(left + 0.5 / px_per_mm, top - 0.5 / px_per_mm);
  const int side = static_cast<int>(std::lround(board_.marker_mm * px_per_mm));
  for (const auto& m : markers_) {
    cv::Mat marker;
    cv::aruco::drawMarker(dictionary_, m.id, side, marker, 1);
    cv::cvtColor(marker, marker, cv::COLOR_GRAY2BGR);
    const int u = static_cast<int>(std::lround((m.corners_in_room[0].x() - left) * px_per_mm));
    const int v = static_cast<int>(std::lround((top - m.corners_in_room[0].y()) * px_per_mm));
    marker.copyTo(art(cv::Rect(u, v, side, side)));
  }
  return art;
}

std::vector<PlanarCorrespondence> ArucoTarget::Detect(const cv::Mat& image) const {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary_, corners, ids, parameters_);
  std::vector<PlanarCorrespondence> out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto it = index_by_id_.find(ids[i]);
    if (it == index_by_id_.end()) continue;  // a marker of another board
    const auto& m = markers_[it->second];
    // OpenCV returns corners in the marker's own order (top-left first, clockwise as drawn), however
    // the marker appears rotated in the image.
    for (int k = 0; k < 4; ++k) out.push_back({m.corners_in_room[k], Eigen::Vector2d(corners[i][k].x, corners[i][k].y), m.id});
  }
  return out;
}

std::vector<PlanarCorrespondence> ArucoTarget::Detect(const cv::Mat& image, const PinholeCamera&,
                                                     const Eigen::Isometry3d*) const {
  return Detect(image);
}

TrocarPose ArucoTarget::Estimate(const cv::Mat& image, const PinholeCamera& camera,
                                 const std::optional<MotionPrior>& prior) const {
  return EstimatePlanarPose(Detect(image), camera, detector_.pose, prior);
}

}  // namespace st::vision
