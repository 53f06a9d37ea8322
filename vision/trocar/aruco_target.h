// A ceiling target made of an ArUco grid board (OpenCV aruco): the project's second target kind and the
// baseline the cross poster is measured against on the same printed area.
// Thread-safety: an ArucoTarget is immutable after construction; detect() and estimate() are const and
// may be called from several threads at once.
#pragma once
#include <Eigen/Core>
#include <map>
#include <opencv2/aruco.hpp>
#include <optional>
#include <string>

#include "vision/camera/camera_model.h"
#include "vision/trocar/ceiling_target.h"
#include "vision/trocar/planar_pose.h"

namespace st::vision {

struct ArucoBoardOptions {
  // Dictionary: 4x4 bits give the largest cells for a given marker size, so the most range; 50 codes
  // cover any ceiling grid we print.
  std::string dictionary = "DICT_4X4_50";
  // Marker side, mm. At 1.7 m a 640x480 camera with 70 degrees across sees 1 mm as ~0.26 px: a 150 mm
  // marker spans ~39 px, 6 cells of ~6.5 px each, comfortably decodable.
  double marker_mm = 150.0;
  // Gap between markers, mm. A quarter of the marker keeps borders apart under blur.
  double separation_mm = 40.0;
  std::string Check() const;
};

// One marker's corners in the room (mm, z = 0), in ArUco order: top-left, top-right, bottom-right,
// bottom-left as printed (x right, y up on the printed face).
struct ArucoMarkerPlacement {
  int id = 0;
  std::array<Eigen::Vector3d, 4> corners_in_room;
};

struct ArucoDetectorOptions {
  // Corner refinement: sub-pixel corners on the marker borders, as accuracy-minded users of aruco set.
  bool subpixel_corners = true;
  PlanarPoseOptions pose;
  std::string Check() const;
};

class ArucoTarget : public CeilingTarget {
 public:
  // Designs the largest grid of markers that fits the area (mm) centred on the room origin.
  // Throws std::invalid_argument when not even a 2x2 grid fits or the options are invalid.
  ArucoTarget(double area_width_mm, double area_height_mm, ArucoBoardOptions board = {},
              ArucoDetectorOptions detector = {});

  const std::vector<ArucoMarkerPlacement>& markers() const { return markers_; }
  const ArucoBoardOptions& board_options() const { return board_; }

  // The printable art at px_per_mm with the room position of its top-left pixel centre, so that pixel
  // (u, v) lies at (top_left.x + u / px_per_mm, top_left.y - v / px_per_mm, 0) as for the poster PNG.
  cv::Mat DrawArt(double px_per_mm, Eigen::Vector2d* top_left_mm) const;

  // Marker corners found in a (distorted) image, as correspondences to room points. ArUco's detector
  // has no search-region mode, so the prediction is not used: every frame is a full detection.
  std::vector<PlanarCorrespondence> Detect(const cv::Mat& image) const;
  std::vector<PlanarCorrespondence> Detect(const cv::Mat& image, const PinholeCamera& camera,
                                           const Eigen::Isometry3d* predicted_room_from_camera) const override;
  // Detection plus planar pose.
  TrocarPose Estimate(const cv::Mat& image, const PinholeCamera& camera,
                      const std::optional<MotionPrior>& prior = std::nullopt) const;

 private:
  ArucoBoardOptions board_;
  ArucoDetectorOptions detector_;
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> parameters_;
  std::vector<ArucoMarkerPlacement> markers_;
  std::map<int, std::size_t> index_by_id_;
  double width_mm_, height_mm_;
};

}  // namespace st::vision
