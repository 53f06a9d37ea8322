// Markerless mode: the trocar camera's rotation relative to a reference frame from natural ceiling
// features (tiles, lamps, vents, anything textured) in a user-given region of interest, for ceilings
// without a poster.
//
// Model. The ceiling is a plane; its points seen in the reference frame (undistorted normalised x_ref)
// and in the current one (x_cur) are related by the homography
//   x_cur ~ H x_ref,   H = R + t m^T        (m: the plane's normal over its distance, reference frame)
// where X_cur = R X_ref + t maps reference-camera to current-camera coordinates. The camera rides on the
// trocar, which turns about its incision: the pivot q (camera frame, from the rig) does not move, so
// q = R q + t and
//   H(R, m) = R + (q - R q) m^T.
// A general homography cannot tell a small rotation about an axis parallel to the ceiling from a
// translation along it (both shift the image; only the perspective terms differ), and a pivoting
// trocar's camera moves tens of millimetres: decomposing a free H measured rotation to no better than
// half a degree. Tying t to R removes that ambiguity. R (angle-axis) and m are found by Ceres over the
// inliers of a RANSAC homography, from the previous frame's answer, with the reprojection error in pixels
// under a Cauchy loss and a weak prior holding m where it was (m is unobservable until the camera has
// turned: t vanishes with R - I). The first m is a plane facing the camera at ceiling_distance_mm.
//
// Tracking. Features (Shi-Tomasi corners in the region of interest) are followed frame to frame by
// pyramidal Lucas-Kanade with a forward-backward check, each keeping its reference-frame coordinates,
// so the rotation is always measured against the reference frame, not chained from frame to frame. When
// too few remain (occluded, left the view, rejected by RANSAC), new corners are detected in the region
// and given reference coordinates through the current H^-1, inheriting the current estimate's error: over
// thousands of frames with occluders passing, those generations would random-walk. So the estimate is
// then anchored: the current frame is resampled into the reference view through H (a planar ceiling
// then looks as it did, whatever the rotation), the reference frame's own corners are found in it by
// Lucas-Kanade (a residual of a pixel or less), mapped back, and R and m are refitted on them alone
// whenever enough are in view. The frame-to-frame tracks carry the estimate where they are not.
//
// Thread-safety: a MarkerlessRotationTracker holds the state of one camera stream and is not
// thread-safe; use one per stream.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"

namespace st::vision {

struct MarkerlessOptions {
  cv::Rect roi;                    // where features are taken, px; empty: the whole image
  int max_features = 250;          // corners kept; a homography needs 4, RANSAC and noise want many more
  int min_features = 120;          // fewer than this tracked: detect new ones
  double corner_quality = 0.01;    // Shi-Tomasi, relative to the strongest corner (OpenCV's usual value)
  double min_distance_px = 10.0;   // between corners: spread them over the region
  int window_px = 21;              // Lucas-Kanade window: wide enough for JPEG and sensor noise
  int pyramid_levels = 3;          // handles 20-30 px of motion between frames at 30 Hz
  double max_forward_backward_px = 0.5;  // a track whose return misses its start by more is dropped
  double ransac_px = 1.0;          // homography inlier threshold, px
  int min_inliers = 12;            // fewer: the frame is lost (the state stays, the next frame retries)
  double ceiling_distance_mm = 1400.0;  // first guess of the ceiling's distance (standard range 1100-1700)
  double plane_prior = 0.5;        // relative standard deviation of the prior holding m at its last value
  double max_anchor_correction_px = 3.0;  // a reference corner found further from where H puts it is a mismatch
  double max_anchor_error = 12.0;  // Lucas-Kanade's mean absolute patch difference (grey levels): above, occluded
  std::string Check() const;
};

struct MarkerlessFrame {
  bool ok = false;
  // Rotation of the current camera in the reference camera's frame (its columns are the current
  // camera's axes in reference coordinates).
  Eigen::Matrix3d reference_from_camera = Eigen::Matrix3d::Identity();
  int features = 0;    // tracked into this frame
  int inliers = 0;     // of the homography
  int anchored = 0;    // reference-frame corners found again in this frame (0: none in view)
  double rms_px = 0;   // of the inliers, px
};

class MarkerlessRotationTracker {
 public:
  // pivot_in_camera_mm: the incision point in the camera frame (the rig's trocar origin). Throws
  // std::invalid_argument for an invalid camera or options, or an roi outside the image.
  MarkerlessRotationTracker(PinholeCamera camera, const Eigen::Vector3d& pivot_in_camera_mm, MarkerlessOptions options = {});

  // The first frame (or the first after Reset) becomes the reference. A frame of the wrong size or
  // type throws std::invalid_argument; a frame with too little texture is a not-ok result.
  MarkerlessFrame Track(const cv::Mat& bgr);
  void Reset();

 private:
  void DetectNewFeatures(const cv::Mat& grey);
  // Updates R, m and H from correspondences (undistorted normalised); false when the solve fails.
  bool FitPivotHomography(const std::vector<Eigen::Vector2d>& reference_norm, const std::vector<Eigen::Vector2d>& current_norm);
  void AnchorToReference(const cv::Mat& grey, std::vector<Eigen::Vector2d>& reference_norm,
                         std::vector<Eigen::Vector2d>& current_norm) const;

  PinholeCamera camera_;
  MarkerlessOptions options_;
  cv::Rect roi_;
  cv::Mat previous_grey_;
  cv::Mat reference_grey_;
  cv::Mat reference_rays_;                       // CV_32FC2: undistorted normalised coordinates per pixel
  std::vector<cv::Point2f> anchors_px_;          // the reference frame's corners, px
  std::vector<Eigen::Vector2d> anchors_norm_;    // and normalised
  cv::Rect anchor_box_;                          // around them, px
  std::vector<cv::Point2f> points_px_;           // where each feature is in the previous frame
  std::vector<Eigen::Vector2d> reference_norm_;  // its undistorted normalised reference coordinates
  Eigen::Vector3d pivot_in_camera_mm_;
  Eigen::Matrix3d current_from_reference_h_ = Eigen::Matrix3d::Identity();  // H above
  Eigen::Vector3d current_from_reference_w_ = Eigen::Vector3d::Zero();      // R above, angle-axis
  Eigen::Vector3d plane_m_ = Eigen::Vector3d::Zero();                       // m above, 1/mm
  bool has_reference_ = false;
};

}  // namespace st::vision
