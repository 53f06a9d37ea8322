// Model and tracking at the top of markerless_rotation.h.
#include "vision/trocar/markerless_rotation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace st::vision {
namespace {

// x_cur = hnormalise(R x_ref + (q - R q) (m . x_ref)), compared in pixels.
struct PivotHomographyResidual {
  PivotHomographyResidual(const Eigen::Vector2d& ref, const Eigen::Vector2d& cur, const Eigen::Vector3d& q, double fx)
      : ref_(ref), cur_(cur), q_(q), fx_(fx) {}
  template <typename T>
  bool operator()(const T* w, const T* m, T* residual) const {
    const T x[3] = {T(ref_.x()), T(ref_.y()), T(1)};
    const T q[3] = {T(q_.x()), T(q_.y()), T(q_.z())};
    T rx[3], rq[3];
    ceres::AngleAxisRotatePoint(w, x, rx);
    ceres::AngleAxisRotatePoint(w, q, rq);
    const T s = m[0] * x[0] + m[1] * x[1] + m[2] * x[2];
    T p[3];
    for (int k = 0; k < 3; ++k) p[k] = rx[k] + (q[k] - rq[k]) * s;
    residual[0] = (p[0] / p[2] - T(cur_.x())) * T(fx_);
    residual[1] = (p[1] / p[2] - T(cur_.y())) * T(fx_);
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector2d& ref, const Eigen::Vector2d& cur, const Eigen::Vector3d& q, double fx) {
    return new ceres::AutoDiffCostFunction<PivotHomographyResidual, 2, 3, 3>(new PivotHomographyResidual(ref, cur, q, fx));
  }
  Eigen::Vector2d ref_, cur_;
  Eigen::Vector3d q_;
  double fx_;
};

// (m - m0) / sigma: holds the plane where it was while the motion cannot tell.
struct PlanePrior {
  PlanePrior(const Eigen::Vector3d& m0, double sigma) : m0_(m0), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* m, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (m[k] - T(m0_[k])) / T(sigma_);
    return true;
  }
  Eigen::Vector3d m0_;
  double sigma_;
};

Eigen::Matrix3d RotationFromAngleAxis(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

}  // namespace

std::string MarkerlessOptions::Check() const {
  if (roi.width < 0 || roi.height < 0) return "roi must not have a negative size";
  if (max_features < 8) return "max_features must be at least 8";
  if (min_features < 4 || min_features > max_features) return "min_features must be in [4, max_features]";
  if (!(corner_quality > 0 && corner_quality < 1)) return "corner_quality must be in (0, 1)";
  if (!(min_distance_px >= 1)) return "min_distance_px must be at least 1";
  if (window_px < 5 || window_px % 2 == 0) return "window_px must be odd and at least 5";
  if (pyramid_levels < 0 || pyramid_levels > 6) return "pyramid_levels must be in [0, 6]";
  if (!(max_forward_backward_px > 0)) return "max_forward_backward_px must be positive";
  if (!(ransac_px > 0)) return "ransac_px must be positive";
  if (min_inliers < 4) return "min_inliers must be at least 4";
  if (!(ceiling_distance_mm > 0)) return "ceiling_distance_mm must be positive";
  if (!(plane_prior > 0)) return "plane_prior must be positive";
  if (!(max_anchor_correction_px > 0)) return "max_anchor_correction_px must be positive";
  if (!(max_anchor_error > 0)) return "max_anchor_error must be positive";
  return "";
}

MarkerlessRotationTracker::MarkerlessRotationTracker(PinholeCamera camera, const Eigen::Vector3d& pivot_in_camera_mm,
                                                     MarkerlessOptions options)
    : camera_(std::move(camera)), options_(options), pivot_in_camera_mm_(pivot_in_camera_mm) {
  if (!pivot_in_camera_mm_.allFinite()) throw std::invalid_argument("markerless tracker: the pivot must be finite");
  if (const std::string e = camera_.Check(); !e.empty()) throw std::invalid_argument("markerless camera: " + e);
  if (const std::string e = options_.Check(); !e.empty()) throw std::invalid_argument("markerless options: " + e);
  const cv::Rect image(0, 0, camera_.width, camera_.height);
  roi_ = options_.roi.area() > 0 ? options_.roi : image;
  if ((roi_ & image) != roi_) throw std::invalid_argument("markerless options: the roi lies outside the image");
  reference_rays_ = NormalizedCoordinateMap(camera_);
  Reset();
}

void MarkerlessRotationTracker::Reset() {
  has_reference_ = false;
  points_px_.clear();
  reference_norm_.clear();
  current_from_reference_h_.setIdentity();
  current_from_reference_w_.setZero();
  plane_m_ = Eigen::Vector3d(0, 0, 1.0 / options_.ceiling_distance_mm);
  previous_grey_.release();
  reference_grey_.release();
  anchors_px_.clear();
  anchors_norm_.clear();
}

void MarkerlessRotationTracker::DetectNewFeatures(const cv::Mat& grey) {
  cv::Mat mask = cv::Mat::zeros(grey.size(), CV_8U);
  mask(roi_).setTo(255);
  for (const auto& p : points_px_) cv::circle(mask, p, static_cast<int>(options_.min_distance_px), cv::Scalar(0), -1);
  std::vector<cv::Point2f> corners;
  const int wanted = options_.max_features - static_cast<int>(points_px_.size());
  if (wanted <= 0) return;
  cv::goodFeaturesToTrack(grey, corners, wanted, options_.corner_quality, options_.min_distance_px, mask);
  if (corners.empty()) return;
  cv::cornerSubPix(grey, corners, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 0.01));
  const Eigen::Matrix3d reference_from_current_h = current_from_reference_h_.inverse();
  for (const auto& c : corners) {
    const Eigen::Vector2d n = camera_.undistort_to_normalized(Eigen::Vector2d(c.x, c.y));
    const Eigen::Vector3d r = reference_from_current_h * n.homogeneous();
    if (!(std::abs(r.z()) > 1e-12)) continue;
    points_px_.push_back(c);
    reference_norm_.push_back(r.hnormalized());
  }
}

bool MarkerlessRotationTracker::FitPivotHomography(const std::vector<Eigen::Vector2d>& reference_norm,
                                                   const std::vector<Eigen::Vector2d>& current_norm) {
  double w[3] = {current_from_reference_w_.x(), current_from_reference_w_.y(), current_from_reference_w_.z()};
  double m[3] = {plane_m_.x(), plane_m_.y(), plane_m_.z()};
  ceres::Problem problem;
  for (size_t i = 0; i < reference_norm.size(); ++i)
    problem.AddResidualBlock(PivotHomographyResidual::Create(reference_norm[i], current_norm[i], pivot_in_camera_mm_, camera_.fx),
                             new ceres::CauchyLoss(1.0), w, m);
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PlanePrior, 3, 3>(new PlanePrior(plane_m_, options_.plane_prior * plane_m_.norm())), nullptr, m);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 20;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  const Eigen::Vector3d w_new(w[0], w[1], w[2]), m_new(m[0], m[1], m[2]);
  if (!summary.IsSolutionUsable() || !w_new.allFinite() || !m_new.allFinite()) return false;
  current_from_reference_w_ = w_new;
  plane_m_ = m_new;
  const Eigen::Matrix3d r = RotationFromAngleAxis(w_new);
  current_from_reference_h_ = r + (pivot_in_camera_mm_ - r * pivot_in_camera_mm_) * plane_m_.transpose();
  return true;
}

void MarkerlessRotationTracker::AnchorToReference(const cv::Mat& grey, std::vector<Eigen::Vector2d>& reference_norm,
                                                  std::vector<Eigen::Vector2d>& current_norm) const {
  reference_norm.clear();
  current_norm.clear();
  if (anchors_px_.empty()) return;
  // The current frame resampled into the reference view through the current H: a planar ceiling then
  // looks as it did in the reference, whatever the rotation, and Lucas-Kanade needs only the residual.
  const cv::Rect box = anchor_box_;
  cv::Mat map_x(box.size(), CV_32F), map_y(box.size(), CV_32F);
  for (int v = 0; v < box.height; ++v)
    for (int u = 0; u < box.width; ++u) {
      const cv::Vec2f n = reference_rays_.at<cv::Vec2f>(box.y + v, box.x + u);
      const Eigen::Vector3d x = current_from_reference_h_ * Eigen::Vector3d(n[0], n[1], 1.0);
      Eigen::Vector2d px(-1, -1);
      if (x.z() > 1e-9) px = camera_.project(Eigen::Vector3d(x.x() / x.z(), x.y() / x.z(), 1.0));
      map_x.at<float>(v, u) = static_cast<float>(px.x());
      map_y.at<float>(v, u) = static_cast<float>(px.y());
    }
  cv::Mat warped;
  cv::remap(grey, warped, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<cv::Point2f> start, found, back;
  for (const auto& p : anchors_px_) start.push_back(p - cv::Point2f(static_cast<float>(box.x), static_cast<float>(box.y)));
  found = start;
  std::vector<std::uint8_t> status_f, status_b;
  std::vector<float> err;
  const cv::Size window(options_.window_px, options_.window_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(reference_grey_(box), warped, start, found, status_f, err, window, 1, stop, cv::OPTFLOW_USE_INITIAL_FLOW);
  back = start;
  cv::calcOpticalFlowPyrLK(warped, reference_grey_(box), found, back, status_b, err, window, 1, stop, cv::OPTFLOW_USE_INITIAL_FLOW);
  const cv::Rect inside(1, 1, box.width - 2, box.height - 2);
  for (size_t i = 0; i < start.size(); ++i) {
    if (!status_f[i] || !status_b[i] || cv::norm(back[i] - start[i]) > options_.max_forward_backward_px) continue;
    if (cv::norm(found[i] - start[i]) > options_.max_anchor_correction_px) continue;
    if (!inside.contains(cv::Point(static_cast<int>(found[i].x), static_cast<int>(found[i].y)))) continue;
    // Where the corner is in the current image: the map at its (sub-pixel) place in the warped view.
    const int u0 = static_cast<int>(found[i].x), v0 = static_cast<int>(found[i].y);
    const float au = found[i].x - static_cast<float>(u0), av = found[i].y - static_cast<float>(v0);
    auto bilinear = [&](const cv::Mat& m) {
      return (1 - av) * ((1 - au) * m.at<float>(v0, u0) + au * m.at<float>(v0, u0 + 1)) +
             av * ((1 - au) * m.at<float>(v0 + 1, u0) + au * m.at<float>(v0 + 1, u0 + 1));
    };
    const Eigen::Vector2d current_px(bilinear(map_x), bilinear(map_y));
    if (current_px.x() < 0 || current_px.y() < 0 || current_px.x() > grey.cols - 1 || current_px.y() > grey.rows - 1) continue;
    // A corner hidden by an occluder moves with the occluder, not the ceiling: the warped view must
    // still look like the reference there.
    if (err[i] > options_.max_anchor_error) continue;
    reference_norm.push_back(anchors_norm_[i]);
    current_norm.push_back(camera_.undistort_to_normalized(current_px));
  }
}

MarkerlessFrame MarkerlessRotationTracker::Track(const cv::Mat& bgr) {
  if (bgr.cols != camera_.width || bgr.rows != camera_.height || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1))
    throw std::invalid_argument("markerless tracker: the frame must be 8-bit grey or BGR of the camera's size");
  cv::Mat grey;
  if (bgr.channels() == 3) cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  else grey = bgr.clone();

  MarkerlessFrame out;
  if (!has_reference_) {
    Reset();
    DetectNewFeatures(grey);
    previous_grey_ = grey;
    reference_grey_ = grey;
    anchors_px_ = points_px_;
    anchors_norm_ = reference_norm_;
    anchor_box_ = cv::boundingRect(anchors_px_) + cv::Size(1, 1);
    anchor_box_ = cv::Rect(anchor_box_.x - options_.window_px, anchor_box_.y - options_.window_px,
                           anchor_box_.width + 2 * options_.window_px, anchor_box_.height + 2 * options_.window_px) &
                  cv::Rect(0, 0, grey.cols, grey.rows);
    has_reference_ = static_cast<int>(points_px_.size()) >= options_.min_inliers;
    out.ok = has_reference_;
    out.features = static_cast<int>(points_px_.size());
    out.inliers = out.features;
    return out;
  }

  // Lucas-Kanade both ways; a track that does not come back to where it started is dropped.
  std::vector<cv::Point2f> forward, backward;
  std::vector<std::uint8_t> status_f, status_b;
  std::vector<float> err;
  const cv::Size window(options_.window_px, options_.window_px);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
  if (!points_px_.empty()) {
    cv::calcOpticalFlowPyrLK(previous_grey_, grey, points_px_, forward, status_f, err, window, options_.pyramid_levels, stop);
    cv::calcOpticalFlowPyrLK(grey, previous_grey_, forward, backward, status_b, err, window, options_.pyramid_levels, stop);
  }
  std::vector<cv::Point2f> kept_px;
  std::vector<Eigen::Vector2d> kept_ref;
  std::vector<cv::Point2f> ref_pts, cur_pts;  // normalised, for the homography
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  for (size_t i = 0; i < points_px_.size(); ++i) {
    if (!status_f[i] || !status_b[i]) continue;
    if (cv::norm(backward[i] - points_px_[i]) > options_.max_forward_backward_px) continue;
    if (!image.contains(cv::Point(static_cast<int>(forward[i].x), static_cast<int>(forward[i].y)))) continue;
    const Eigen::Vector2d n = camera_.undistort_to_normalized(Eigen::Vector2d(forward[i].x, forward[i].y));
    kept_px.push_back(forward[i]);
    kept_ref.push_back(reference_norm_[i]);
    ref_pts.emplace_back(static_cast<float>(reference_norm_[i].x()), static_cast<float>(reference_norm_[i].y()));
    cur_pts.emplace_back(static_cast<float>(n.x()), static_cast<float>(n.y()));
  }
  out.features = static_cast<int>(kept_px.size());
  previous_grey_ = grey;
  points_px_.clear();
  reference_norm_.clear();
  if (out.features < options_.min_inliers) {
    points_px_ = kept_px;
    reference_norm_ = kept_ref;
    DetectNewFeatures(grey);
    return out;
  }

  std::vector<std::uint8_t> inlier;
  const cv::Mat h = cv::findHomography(ref_pts, cur_pts, cv::RANSAC, options_.ransac_px / camera_.fx, inlier, 2000, 0.999);
  if (h.empty()) {
    points_px_ = kept_px;
    reference_norm_ = kept_ref;
    return out;
  }
  Eigen::Matrix3d h_eigen;
  cv::cv2eigen(h, h_eigen);

  // Occluders, moving objects and bad tracks fall out with the RANSAC outliers.
  double sum2 = 0;
  for (size_t i = 0; i < kept_px.size(); ++i) {
    if (!inlier[i]) continue;
    points_px_.push_back(kept_px[i]);
    reference_norm_.push_back(kept_ref[i]);
    const Eigen::Vector3d m = h_eigen * kept_ref[i].homogeneous();
    sum2 += (m.hnormalized() - Eigen::Vector2d(cur_pts[i].x, cur_pts[i].y)).squaredNorm();
  }
  out.inliers = static_cast<int>(points_px_.size());
  if (out.inliers < options_.min_inliers) {
    DetectNewFeatures(grey);
    return out;
  }
  out.rms_px = std::sqrt(sum2 / out.inliers) * camera_.fx;

  std::vector<Eigen::Vector2d> cur_norm;
  for (const auto& p : points_px_) cur_norm.push_back(camera_.undistort_to_normalized(Eigen::Vector2d(p.x, p.y)));
  if (!FitPivotHomography(reference_norm_, cur_norm)) {
    DetectNewFeatures(grey);
    return out;
  }
  // Against the reference itself wherever its corners are in view: drift-free.
  std::vector<Eigen::Vector2d> anchored_ref, anchored_cur;
  AnchorToReference(grey, anchored_ref, anchored_cur);
  out.anchored = static_cast<int>(anchored_ref.size());
  if (out.anchored >= options_.min_inliers) FitPivotHomography(anchored_ref, anchored_cur);
  const Eigen::Matrix3d best = RotationFromAngleAxis(current_from_reference_w_);
  out.ok = true;
  out.reference_from_camera = best.transpose();
  if (out.inliers < options_.min_features) DetectNewFeatures(grey);
  return out;
}

}  // namespace st::vision
