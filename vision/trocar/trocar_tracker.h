// Follows one trocar camera's pose frame by frame from a ceiling target: a constant-velocity Kalman
// filter on the pose predicts where the camera is and how uncertain that is; the target searches only
// where its features should be (tracking mode) when that uncertainty fits its search window, else over
// the whole image; the prediction enters the solve as a prior weighted by its full covariance.
//
// Why a covariance-weighted filter: with few crosses in view (two, the published 80 %-obstruction case)
// one frame fixes the pose well in five directions and poorly in one, a tilt traded against a sideways
// move (rotation by theta and translation by ~Z theta look alike over a small patch of ceiling). Which
// direction is weak depends on where the visible crosses are, so frames pin down one another's weak
// directions once their information is carried forward with the motion model's growth of uncertainty.
// With many crosses the data dominate and the filter follows them.
//
// State: pose (R, c), angular rate omega (room frame, rad/s), velocity v (mm/s); error state
// [delta (room-frame rotation increment), dc, domega, dv] with covariance P (12 x 12). Prediction over dt:
//   R <- Exp(omega dt) R,  c <- c + v dt,  P <- F P F^T + Q,  F = [I 0 dt 0; 0 I 0 dt; 0 0 I 0; 0 0 0 I],
//   Q per axis = q [dt^3/3, dt^2/2; dt^2/2, dt] (white-noise acceleration), q = a^2 / 30 Hz.
// Update: the MAP pose under the prior N(predicted pose, P_pp) is the solve of planar_pose.h; with its
// posterior covariance S and innovation e (posterior minus predicted pose),
//   G = P_{:,pose} P_pp^-1,  x <- x + G e,  P <- P - G (P_pp - S) G^T.
// A posterior whose innovation fails the chi-square gate was not this motion: the data alone decide and
// the filter restarts from them.
//
// Thread-safety: a TrocarTracker keeps per-stream state and is not thread-safe; use one per camera
// stream. The target it refers to is shared and must outlive it.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "vision/trocar/ceiling_target.h"
#include "vision/trocar/trocar_pose.h"

namespace st::vision {

struct TrocarTrackerOptions {
  PlanarPoseOptions pose;
  // 1-sigma motion per frame at 30 Hz the filter allows right after an acquisition, when the velocity is
  // unknown: the published Smart-Trocar bound, 5 mm and 4 degrees per frame.
  double prior_position_mm_per_frame = 5.0;
  double prior_rotation_deg_per_frame = 4.0;
  // RMS acceleration of the white-noise-acceleration motion model over a 30 Hz frame. A trocar is swung
  // by a hand about the incision point: tens of degrees per second squared in tilt and yaw, a few tenths
  // of a metre per second squared at the camera. Larger follows sudden moves better and smooths less.
  double rotation_acceleration_deg_s2 = 40.0;
  double position_acceleration_mm_s2 = 250.0;
  // Squared Mahalanobis distance of the posterior from the prediction (6 degrees of freedom) above which
  // the prediction is dropped and the filter restarts from the data: 22.5 is the 99.9 % point.
  double gate_chi2 = 22.5;
  // Tracking mode only while the prediction's 3-sigma image uncertainty, pixels, fits the edge search
  // window of the target; beyond (a long frame gap, a fresh acquisition) the frame is a full detection.
  double max_tracking_uncertainty_px = 3.0;
  // Frames after a loss during which the prior is not used and every frame is a full detection.
  int full_detections_after_loss = 1;
  // A pose with a reprojection RMS above this is reported as lost: the features were misidentified.
  double max_rms_px = 2.5;
  // Use tracking mode (search where predicted). Off: every frame is a full detection.
  bool tracking_mode = true;
  std::string Check() const;
};

struct TrackedFrame {
  TrocarPose pose;
  bool full_detection = false;  // this frame searched the whole image
};

class TrocarTracker {
 public:
  TrocarTracker(const CeilingTarget& target, PinholeCamera camera, TrocarTrackerOptions options = {});
  // One frame at time t_us (strictly increasing per stream; a repeated or earlier time resets the motion
  // model). Never throws for image content; a frame of the wrong size throws std::invalid_argument.
  // A pose that stays ambiguous (pose.settled() false) is reported with its alternative but neither
  // starts nor moves the motion model.
  TrackedFrame Track(const cv::Mat& image, std::int64_t t_us);
  void Reset();

 private:
  using Matrix12 = Eigen::Matrix<double, 12, 12>;
  struct State {
    Eigen::Isometry3d room_from_camera = Eigen::Isometry3d::Identity();
    Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero(), velocity_mm_s = Eigen::Vector3d::Zero();
    Matrix12 covariance = Matrix12::Identity();
  };
  State Predicted(double dt_s) const;
  TrocarPose Solve(const std::vector<PlanarCorrespondence>& points, const std::optional<State>& predicted) const;
  void Restart(const TrocarPose& pose);
  // Pixels a 1-sigma error of the predicted pose moves a ceiling point near the image centre.
  double UncertaintyPx(const State& predicted) const;

  const CeilingTarget& target_;
  PinholeCamera camera_;
  TrocarTrackerOptions options_;
  std::optional<State> state_;  // after the last valid frame
  std::int64_t state_t_us_ = 0;
  int frames_since_loss_ = 1 << 20;
  std::int64_t last_t_us_ = 0;
  bool has_last_t_ = false;
};

}  // namespace st::vision
