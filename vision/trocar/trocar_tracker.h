// Follows one trocar camera's pose frame by frame from a ceiling target: predicts the pose from the last
// frames, lets the target search only where its features should be (tracking mode), falls back to a full
// detection when that finds too little, and solves with the prediction as a soft motion prior.
// Thread-safety: a TrocarTracker keeps per-stream state and is not thread-safe; use one per camera
// stream. The target it refers to is shared and must outlive it.
#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "vision/trocar/ceiling_target.h"
#include "vision/trocar/trocar_pose.h"

namespace st::vision {

struct TrocarTrackerOptions {
  PlanarPoseOptions pose;
  // Per-frame motion the prior allows (1 sigma) at 30 Hz, scaled with the frame interval. The published
  // Smart-Trocar bound: 5 mm and 4 degrees per frame.
  double prior_position_mm_per_frame = 5.0;
  double prior_rotation_deg_per_frame = 4.0;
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
  TrackedFrame Track(const cv::Mat& image, std::int64_t t_us);
  void Reset();

 private:
  std::optional<Eigen::Isometry3d> Predict(std::int64_t t_us) const;
  TrocarPose Solve(const std::vector<PlanarCorrespondence>& points, const std::optional<Eigen::Isometry3d>& predicted,
                   double dt_frames) const;

  const CeilingTarget& target_;
  PinholeCamera camera_;
  TrocarTrackerOptions options_;
  struct Past {
    std::int64_t t_us;
    Eigen::Isometry3d room_from_camera;
  };
  std::deque<Past> history_;  // last valid poses, newest last
  int frames_since_loss_ = 1 << 20;
  std::int64_t last_t_us_ = 0;
  bool has_last_t_ = false;
};

}  // namespace st::vision
