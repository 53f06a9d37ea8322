#include "vision/trocar/trocar_tracker.h"

#include <cmath>
#include <stdexcept>

namespace st::vision {

std::string TrocarTrackerOptions::Check() const {
  if (const std::string p = pose.Check(); !p.empty()) return p;
  if (!(prior_position_mm_per_frame > 0) || !(prior_rotation_deg_per_frame > 0)) return "prior sigmas must be positive";
  if (full_detections_after_loss < 0) return "full_detections_after_loss must not be negative";
  if (!(max_rms_px > 0)) return "max_rms_px must be positive";
  return "";
}

TrocarTracker::TrocarTracker(const CeilingTarget& target, PinholeCamera camera, TrocarTrackerOptions options)
    : target_(target), camera_(std::move(camera)), options_(std::move(options)) {
  if (const std::string p = options_.Check(); !p.empty()) throw std::invalid_argument("trocar tracker: " + p);
  if (const std::string p = camera_.Check(); !p.empty()) throw std::invalid_argument("trocar tracker camera: " + p);
}

void TrocarTracker::Reset() {
  history_.clear();
  frames_since_loss_ = 1 << 20;
  has_last_t_ = false;
}

std::optional<Eigen::Isometry3d> TrocarTracker::Predict(std::int64_t t_us) const {
  if (history_.empty()) return std::nullopt;
  const Past& last = history_.back();
  if (history_.size() < 2) return last.room_from_camera;
  // Constant velocity over the last interval, in the camera's own frame so that a pivoting trocar's
  // rotation and the translation it drags along stay consistent.
  const Past& prev = history_[history_.size() - 2];
  const double dt = static_cast<double>(last.t_us - prev.t_us);
  if (dt <= 0) return last.room_from_camera;
  const double s = static_cast<double>(t_us - last.t_us) / dt;
  if (s <= 0 || s > 5) return last.room_from_camera;  // too far ahead to extrapolate
  const Eigen::Isometry3d delta = prev.room_from_camera.inverse() * last.room_from_camera;
  const Eigen::AngleAxisd rot(delta.linear());
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = Eigen::AngleAxisd(rot.angle() * s, rot.axis()).toRotationMatrix();
  step.translation() = delta.translation() * s;
  return last.room_from_camera * step;
}

TrocarPose TrocarTracker::Solve(const std::vector<PlanarCorrespondence>& points,
                                const std::optional<Eigen::Isometry3d>& predicted, double dt_frames) const {
  if (static_cast<int>(points.size()) < target_.min_points()) {
    TrocarPose lost;
    lost.points = static_cast<int>(points.size());
    return lost;
  }
  std::optional<MotionPrior> prior;
  if (predicted) {
    MotionPrior p;
    p.predicted_room_from_camera = *predicted;
    const double scale = std::max(1.0, dt_frames);
    p.position_sigma_mm = options_.prior_position_mm_per_frame * scale;
    p.rotation_sigma_rad = options_.prior_rotation_deg_per_frame * M_PI / 180.0 * scale;
    prior = p;
  }
  TrocarPose pose = EstimatePlanarPose(points, camera_, options_.pose, prior);
  if (pose.valid() && pose.rms_px > options_.max_rms_px) pose.status = PoseStatus::kLost;
  return pose;
}

TrackedFrame TrocarTracker::Track(const cv::Mat& image, std::int64_t t_us) {
  if (image.cols != camera_.width || image.rows != camera_.height)
    throw std::invalid_argument("frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " but the camera file says " + std::to_string(camera_.width) + "x" +
                                std::to_string(camera_.height));
  if (has_last_t_ && t_us <= last_t_us_) history_.clear();
  const double dt_frames = has_last_t_ && t_us > last_t_us_ ? static_cast<double>(t_us - last_t_us_) / (1e6 / 30.0) : 1.0;
  last_t_us_ = t_us;
  has_last_t_ = true;

  const bool may_track = options_.tracking_mode && frames_since_loss_ > options_.full_detections_after_loss;
  const std::optional<Eigen::Isometry3d> predicted = frames_since_loss_ > options_.full_detections_after_loss
                                                         ? Predict(t_us)
                                                         : std::nullopt;
  TrackedFrame out;
  if (may_track && predicted) {
    out.pose = Solve(target_.Detect(image, camera_, &*predicted), predicted, dt_frames);
  }
  if (!out.pose.valid()) {
    // A loss, or tracking mode found too little: search the whole image. The prior stays (it is soft)
    // unless the last frames were lost too.
    out.full_detection = true;
    out.pose = Solve(target_.Detect(image, camera_, nullptr), predicted, dt_frames);
  }
  if (out.pose.valid()) {
    frames_since_loss_ = std::min(frames_since_loss_ + 1, 1 << 20);
    history_.push_back({t_us, out.pose.room_from_camera});
    while (history_.size() > 2) history_.pop_front();
  } else {
    frames_since_loss_ = 0;
    history_.clear();
  }
  return out;
}

}  // namespace st::vision
