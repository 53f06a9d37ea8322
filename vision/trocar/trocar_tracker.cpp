#include "vision/trocar/trocar_tracker.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace st::vision {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kReferenceRateHz = 30.0;

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

std::string TrocarTrackerOptions::Check() const {
  if (const std::string p = pose.Check(); !p.empty()) return p;
  if (!(prior_position_mm_per_frame > 0) || !(prior_rotation_deg_per_frame > 0)) return "prior sigmas must be positive";
  if (!(rotation_acceleration_deg_s2 > 0) || !(position_acceleration_mm_s2 > 0)) return "accelerations must be positive";
  if (!(gate_chi2 > 0)) return "gate_chi2 must be positive";
  if (!(max_tracking_uncertainty_px > 0)) return "max_tracking_uncertainty_px must be positive";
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
  state_.reset();
  frames_since_loss_ = 1 << 20;
  has_last_t_ = false;
}

TrocarTracker::State TrocarTracker::Predicted(double dt_s) const {
  State s = *state_;
  s.room_from_camera.linear() = Exp(s.omega_rad_s * dt_s) * state_->room_from_camera.linear();
  s.room_from_camera.translation() += s.velocity_mm_s * dt_s;
  Matrix12 F = Matrix12::Identity();
  F.block<3, 3>(0, 6) = dt_s * Eigen::Matrix3d::Identity();
  F.block<3, 3>(3, 9) = dt_s * Eigen::Matrix3d::Identity();
  s.covariance = F * state_->covariance * F.transpose();
  const double a_rot = options_.rotation_acceleration_deg_s2 * kDeg, a_pos = options_.position_acceleration_mm_s2;
  for (const auto& [pose_index, q] : {std::pair{0, a_rot * a_rot / kReferenceRateHz}, std::pair{3, a_pos * a_pos / kReferenceRateHz}}) {
    const int rate_index = pose_index + 6;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    s.covariance.block<3, 3>(pose_index, pose_index) += q * dt_s * dt_s * dt_s / 3 * I;
    s.covariance.block<3, 3>(pose_index, rate_index) += q * dt_s * dt_s / 2 * I;
    s.covariance.block<3, 3>(rate_index, pose_index) += q * dt_s * dt_s / 2 * I;
    s.covariance.block<3, 3>(rate_index, rate_index) += q * dt_s * I;
  }
  return s;
}

double TrocarTracker::UncertaintyPx(const State& predicted) const {
  const Eigen::Matrix3d R = predicted.room_from_camera.linear();
  const Eigen::Vector3d c = predicted.room_from_camera.translation();
  const Eigen::Matrix<double, 6, 6> P = predicted.covariance.topLeftCorner<6, 6>();
  double worst = 0;
  // The image centre and four points half-way to its corners, on the ceiling plane z = 0.
  for (const auto& [u, v] : {std::pair{0.5, 0.5}, std::pair{0.25, 0.25}, std::pair{0.75, 0.25}, std::pair{0.25, 0.75},
                             std::pair{0.75, 0.75}}) {
    const Eigen::Vector2d n = camera_.undistort_to_normalized({u * camera_.width, v * camera_.height});
    const Eigen::Vector3d ray = R * Eigen::Vector3d(n.x(), n.y(), 1.0);
    if (ray.z() >= -1e-6) continue;  // not towards the ceiling
    const Eigen::Vector3d p_in_room = c + (-c.z() / ray.z()) * ray;
    const Eigen::Vector3d p_in_camera = R.transpose() * (p_in_room - c);
    // p_in_camera under Exp(delta) R and c + dc: d/d(delta) = R^T [p - c]x, d/d(dc) = -R^T.
    Eigen::Matrix<double, 3, 6> dp;
    dp << R.transpose() * Skew(p_in_room - c), -R.transpose();
    const double z = p_in_camera.z();
    Eigen::Matrix<double, 2, 3> dpx;
    dpx << camera_.fx / z, 0, -camera_.fx * p_in_camera.x() / (z * z), 0, camera_.fy / z, -camera_.fy * p_in_camera.y() / (z * z);
    const Eigen::Matrix<double, 2, 6> J = dpx * dp;
    const Eigen::Matrix2d S = J * P * J.transpose();
    worst = std::max(worst, std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues()(1))));
  }
  return worst;
}

TrocarPose TrocarTracker::Solve(const std::vector<PlanarCorrespondence>& points, const std::optional<State>& predicted) const {
  if (static_cast<int>(points.size()) < target_.min_points()) {
    TrocarPose lost;
    lost.points = static_cast<int>(points.size());
    return lost;
  }
  std::optional<MotionPrior> prior;
  if (predicted) {
    MotionPrior p;
    p.predicted_room_from_camera = predicted->room_from_camera;
    p.information = predicted->covariance.topLeftCorner<6, 6>().inverse();
    p.gate_chi2 = options_.gate_chi2;
    prior = p;
  }
  TrocarPose pose = EstimatePlanarPose(points, camera_, options_.pose, prior);
  if (pose.valid() && pose.rms_px > options_.max_rms_px) pose.status = PoseStatus::kLost;
  return pose;
}

void TrocarTracker::Restart(const TrocarPose& pose) {
  State s;
  s.room_from_camera = pose.room_from_camera;
  s.covariance.setZero();
  s.covariance.topLeftCorner<6, 6>() = pose.covariance;
  const double w = options_.prior_rotation_deg_per_frame * kDeg * kReferenceRateHz;
  const double v = options_.prior_position_mm_per_frame * kReferenceRateHz;
  s.covariance.block<3, 3>(6, 6) = w * w * Eigen::Matrix3d::Identity();
  s.covariance.block<3, 3>(9, 9) = v * v * Eigen::Matrix3d::Identity();
  state_ = s;
}

TrackedFrame TrocarTracker::Track(const cv::Mat& image, std::int64_t t_us) {
  if (image.cols != camera_.width || image.rows != camera_.height)
    throw std::invalid_argument("frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " but the camera file says " + std::to_string(camera_.width) + "x" +
                                std::to_string(camera_.height));
  if (has_last_t_ && t_us <= last_t_us_) state_.reset();
  last_t_us_ = t_us;
  has_last_t_ = true;

  std::optional<State> predicted;
  if (state_ && frames_since_loss_ > options_.full_detections_after_loss)
    predicted = Predicted(static_cast<double>(t_us - state_t_us_) * 1e-6);
  TrackedFrame out;
  std::vector<PlanarCorrespondence> points;
  if (options_.tracking_mode && predicted && 3.0 * UncertaintyPx(*predicted) <= options_.max_tracking_uncertainty_px) {
    points = target_.Detect(image, camera_, &predicted->room_from_camera);
    out.pose = Solve(points, predicted);
  }
  if (!out.pose.settled()) {
    // A loss, an ambiguity, an uncertain prediction, or tracking mode found too little: search the whole image. The
    // prior stays (it is soft) unless the last frames were lost too.
    out.full_detection = true;
    points = target_.Detect(image, camera_, nullptr);
    out.pose = Solve(points, predicted);
  }
  // Only a settled pose moves the filter: an unsettled ambiguity could start it on the wrong solution.
  if (out.pose.settled() && predicted) {
    const Eigen::Matrix<double, 6, 6> P_pp = predicted->covariance.topLeftCorner<6, 6>();
    Eigen::Matrix<double, 6, 1> innovation;
    innovation << Log(out.pose.room_from_camera.linear() * predicted->room_from_camera.linear().transpose()),
        out.pose.room_from_camera.translation() - predicted->room_from_camera.translation();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> P_pp_ldlt(P_pp);
    if (innovation.dot(P_pp_ldlt.solve(innovation)) > options_.gate_chi2) {
      // Not the motion the filter expected (a bump, a misread frame before): the data alone decide.
      out.pose = Solve(points, std::nullopt);
      if (out.pose.settled()) Restart(out.pose);
    } else {
      const Eigen::Matrix<double, 12, 6> G = P_pp_ldlt.solve(predicted->covariance.leftCols<6>().transpose()).transpose();
      State s = *predicted;
      s.room_from_camera = out.pose.room_from_camera;
      s.omega_rad_s += G.middleRows<3>(6) * innovation;
      s.velocity_mm_s += G.middleRows<3>(9) * innovation;
      s.covariance = predicted->covariance - G * (P_pp - out.pose.covariance) * G.transpose();
      s.covariance = 0.5 * (s.covariance + s.covariance.transpose()).eval();
      state_ = s;
    }
  } else if (out.pose.settled()) {
    Restart(out.pose);
  }
  if (out.pose.settled()) {
    frames_since_loss_ = std::min(frames_since_loss_ + 1, 1 << 20);
    state_t_us_ = t_us;
  } else {
    frames_since_loss_ = 0;
    state_.reset();
  }
  return out;
}

}  // namespace st::vision
