// Camera pose from a flat ceiling target.
//
// Unknowns: room_from_camera = (R, c), R as an angle-axis vector w (camera axes in the room), c the camera
// centre in the room (mm). A target point P (room, z = 0) is seen at
//   p_in_camera = R^T (P - c),   r_i = project(p_in_camera) - observed_px          (2 residuals, px)
// with the full distorted camera model. With a motion prior (R0, c0, sigma_w, sigma_c):
//   e = [log(R R0^T); c - c0],   r_prior = diag(1/sigma_w, 1/sigma_c) e                (3 + 3 residuals)
// under a Cauchy loss of scale 1 (one sigma), so that a prior the data contradicts fades instead of pulling;
// or, with a filter's information matrix W = L L^T, r_prior = sigma_px L^T e under a Huber loss at the
// gate (sigma_px, the points' pixel noise, puts the prior on the pixel scale of the data terms).
// Cost: sum_i huber(|r_i|^2) + cauchy(|r_rot|^2 + |r_pos|^2), minimised by Levenberg-Marquardt from
// each of the two solutions of IPPE (Collins and Bartoli 2014) on undistorted points; a flat target seen
// at a small angle has two poses that fit nearly as well, so both are refined and compared.
// Silhouette dilations: kDilationClasses more unknowns delta_k (px), point i seen at
// observed - sum_j delta_{k_ij} b_ij over its two edges j (PlanarCorrespondence::dilation_px and
// dilation_class), each with the prior residual delta_k sigma_px / sigma_delta.
// Covariance: (J^T J / sigma^2 + J_prior^T J_prior)^-1 at the optimum, sigma^2 the inlier residual
// variance, marginalised over delta, mapped from the angle-axis parameters to a room-frame rotation
// increment.
#include "vision/trocar/planar_pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <map>
#include <stdexcept>

namespace st::vision {

const char* ToString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kAmbiguous: return "ambiguous";
    case PoseStatus::kLost: return "lost";
  }
  return "lost";
}

std::string PlanarPoseOptions::Check() const {
  if (!(huber_px > 0)) return "huber_px must be positive";
  if (!(ambiguity_cost_ratio >= 1)) return "ambiguity_cost_ratio must be at least 1";
  if (!(inlier_px > 0)) return "inlier_px must be positive";
  if (!(point_sigma_px > 0)) return "point_sigma_px must be positive";
  if (max_iterations < 1) return "max_iterations must be positive";
  return "";
}

namespace {

// The reprojection residuals of one group of target points (a cross: 12 points, 24 residuals), without
// their dilation terms: differentiated automatically in the six pose unknowns.
struct TargetGroupResidual {
  TargetGroupResidual(std::vector<Eigen::Vector3d> p, std::vector<Eigen::Vector2d> obs, const PinholeCamera* cam)
      : p_in_room(std::move(p)), observed_px(std::move(obs)), camera(cam) {}

  template <typename T>
  bool operator()(const T* const angle_axis, const T* const centre_mm, T* residual) const {
    T R[9];  // room_from_camera rotation, column-major: R[3 * col + row]
    ceres::AngleAxisToRotationMatrix(angle_axis, R);
    for (std::size_t i = 0; i < p_in_room.size(); ++i) {
      const T d[3] = {T(p_in_room[i].x()) - centre_mm[0], T(p_in_room[i].y()) - centre_mm[1],
                      T(p_in_room[i].z()) - centre_mm[2]};
      // p_in_camera = R^T d: row k of R^T is column k of R.
      T p_in_camera[3];
      for (int k = 0; k < 3; ++k) p_in_camera[k] = R[3 * k] * d[0] + R[3 * k + 1] * d[1] + R[3 * k + 2] * d[2];
      if (p_in_camera[2] <= T(1e-6)) return false;  // behind the camera: reject the step
      T px[2];
      camera->project(p_in_camera, px);
      residual[2 * i] = px[0] - T(observed_px[i].x());
      residual[2 * i + 1] = px[1] - T(observed_px[i].y());
    }
    return true;
  }

  std::vector<Eigen::Vector3d> p_in_room;
  std::vector<Eigen::Vector2d> observed_px;
  const PinholeCamera* camera;
};

// The same with the dilation terms, which are linear in the dilations: their Jacobian is the points'
// dilation_px, written directly, so the automatic derivatives stay six wide whatever the dilation count.
class DilatedTargetGroupCost final : public ceres::CostFunction {
 public:
  DilatedTargetGroupCost(std::vector<Eigen::Vector3d> p, std::vector<Eigen::Vector2d> obs, std::vector<PlanarCorrespondence> edges,
                         const PinholeCamera* cam)
      : edges_(std::move(edges)),
        pose_(new TargetGroupResidual(std::move(p), std::move(obs), cam), 2 * static_cast<int>(edges_.size())) {
    set_num_residuals(2 * static_cast<int>(edges_.size()));
    mutable_parameter_block_sizes()->assign({3, 3, kDilationClasses});
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    double* pose_jacobians[2] = {jacobians ? jacobians[0] : nullptr, jacobians ? jacobians[1] : nullptr};
    if (!pose_.Evaluate(parameters, residuals, jacobians ? pose_jacobians : nullptr)) return false;
    const double* dilation = parameters[2];
    double* dj = jacobians ? jacobians[2] : nullptr;  // row-major, num_residuals x kDilationClasses
    if (dj) std::fill(dj, dj + 2 * edges_.size() * kDilationClasses, 0.0);
    for (std::size_t i = 0; i < edges_.size(); ++i)
      for (std::size_t j = 0; j < 2; ++j) {
        const int k = edges_[i].dilation_class[j];
        const Eigen::Vector2d& b = edges_[i].dilation_px[j];
        residuals[2 * i] += dilation[k] * b.x();
        residuals[2 * i + 1] += dilation[k] * b.y();
        if (dj) {
          dj[(2 * i) * kDilationClasses + k] += b.x();
          dj[(2 * i + 1) * kDilationClasses + k] += b.y();
        }
      }
    return true;
  }

 private:
  std::vector<PlanarCorrespondence> edges_;
  ceres::AutoDiffCostFunction<TargetGroupResidual, ceres::DYNAMIC, 3, 3> pose_;
};

struct MotionPriorResidual {
  // scale_px: the data's pixel sigma, so that the prior and the reprojection errors (in pixels) are
  // weighed as probabilities.
  MotionPriorResidual(const MotionPrior& prior, double scale_px) {
    const Eigen::Matrix3d R0 = prior.predicted_room_from_camera.linear();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R0_row_major[3 * r + k] = R0(r, k);
    c0 = prior.predicted_room_from_camera.translation();
    if (prior.information) {
      // information = L L^T, so |L^T e|^2 = e^T information e.
      const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(0.5 * (*prior.information + prior.information->transpose()));
      sqrt_information = llt.matrixU();
      sqrt_information *= scale_px;
    } else {
      sqrt_information.setZero();
      for (int i = 0; i < 3; ++i) {
        sqrt_information(i, i) = 1.0 / prior.rotation_sigma_rad;
        sqrt_information(3 + i, 3 + i) = 1.0 / prior.position_sigma_mm;
      }
    }
  }

  template <typename T>
  bool operator()(const T* const angle_axis, const T* const centre_mm, T* residual) const {
    T R[9];  // column-major
    ceres::AngleAxisToRotationMatrix(angle_axis, R);
    T M[9];  // R R0^T, the rotation from the prediction to the estimate in the room frame; column-major
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row) {
        T s(0);
        for (int k = 0; k < 3; ++k) s += R[3 * k + row] * T(R0_row_major[3 * col + k]);
        M[3 * col + row] = s;
      }
    T e[6];
    ceres::RotationMatrixToAngleAxis(M, e);
    for (int i = 0; i < 3; ++i) e[3 + i] = centre_mm[i] - T(c0[i]);
    for (int r = 0; r < 6; ++r) {
      T s(0);
      for (int k = r; k < 6; ++k) s += T(sqrt_information(r, k)) * e[k];  // upper triangular
      residual[r] = s;
    }
    return true;
  }

  static ceres::CostFunction* Create(const MotionPrior& prior, double scale_px) {
    return new ceres::AutoDiffCostFunction<MotionPriorResidual, 6, 3, 3>(new MotionPriorResidual(prior, scale_px));
  }

  double R0_row_major[9];
  Eigen::Vector3d c0;
  Eigen::Matrix<double, 6, 6> sqrt_information;
};

// The prior on the silhouette dilations, on the pixel scale of the data terms.
struct DilationPriorResidual {
  template <typename T>
  bool operator()(const T* const dilation, T* residual) const {
    for (int k = 0; k < kDilationClasses; ++k) residual[k] = dilation[k] * T(weight);
    return true;
  }
  double weight;
};

// d(delta)/d(w): how the room-frame rotation increment moves with the angle-axis parameters at w, by
// central differences (the closed form is the inverse of SO(3)'s left Jacobian; this is as exact here).
Eigen::Matrix3d IncrementFromAngleAxis(const double* w) {
  const Eigen::Vector3d w0(w[0], w[1], w[2]);
  const auto rotation = [](const Eigen::Vector3d& v) {
    const double angle = v.norm();
    return angle > 0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  };
  const Eigen::Matrix3d R0t = rotation(w0).transpose();
  Eigen::Matrix3d B;
  constexpr double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[k] = h;
    const Eigen::AngleAxisd plus(rotation(w0 + step) * R0t), minus(rotation(w0 - step) * R0t);
    B.col(k) = (plus.angle() * plus.axis() - minus.angle() * minus.axis()) / (2 * h);
  }
  return B;
}

struct Candidate {
  double angle_axis[3];
  double centre_mm[3];
  double dilation_px[kDilationClasses] = {};
  double cost = 0;        // total, including the prior
  bool ok = false;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double rms_px = 0;
  int inliers = 0;
};

Eigen::Isometry3d ToIsometry(const double* angle_axis, const double* centre_mm) {
  double R[9];
  ceres::AngleAxisToRotationMatrix(angle_axis, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Matrix3d>(R);  // Ceres writes column-major
  T.translation() = Eigen::Vector3d(centre_mm[0], centre_mm[1], centre_mm[2]);
  return T;
}

void Refine(Candidate& c, const std::vector<PlanarCorrespondence>& points, const PinholeCamera& camera,
            const PlanarPoseOptions& options, const std::optional<MotionPrior>& prior) {
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  std::map<int, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < points.size(); ++i)
    groups[points[i].group >= 0 ? points[i].group : -1 - static_cast<int>(i)].push_back(i);
  std::vector<ceres::ResidualBlockId> data_blocks;
  bool dilated = false;
  for (const auto& p : points) {
    dilated = dilated || !p.dilation_px[0].isZero() || !p.dilation_px[1].isZero();
    for (const int k : p.dilation_class)
      if (k < 0 || k >= kDilationClasses) throw std::invalid_argument("planar pose: a dilation class must be in [0, kDilationClasses)");
  }
  dilated = dilated && options.dilation_sigma_px > 0;
  for (double& d : c.dilation_px) d = 0;
  for (const auto& [id, members] : groups) {
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Vector2d> obs;
    std::vector<PlanarCorrespondence> edges;
    for (const std::size_t i : members) {
      p.push_back(points[i].p_in_room);
      obs.push_back(points[i].observed_px);
      edges.push_back(points[i]);
    }
    // The Huber threshold on a group's squared norm grows with its size, so that a group of inliers at
    // huber_px each sits at the threshold whatever its size.
    const double a = options.huber_px * std::sqrt(static_cast<double>(members.size()));
    data_blocks.push_back(problem.AddResidualBlock(new DilatedTargetGroupCost(std::move(p), std::move(obs), std::move(edges), &camera),
                                                   new ceres::HuberLoss(a), c.angle_axis, c.centre_mm, c.dilation_px));
  }
  if (dilated) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DilationPriorResidual, kDilationClasses, kDilationClasses>(
                                 new DilationPriorResidual{options.point_sigma_px / options.dilation_sigma_px}),
                             nullptr, c.dilation_px);
  } else {
    problem.SetParameterBlockConstant(c.dilation_px);
  }
  ceres::ResidualBlockId prior_block = nullptr;
  double scale_px_of_prior = 1.0;
  if (prior) {
    const double scale_px = prior->information ? options.point_sigma_px : 1.0;
    scale_px_of_prior = scale_px;
    ceres::LossFunction* loss = prior->information
                                    ? static_cast<ceres::LossFunction*>(new ceres::HuberLoss(scale_px * std::sqrt(prior->gate_chi2)))
                                    : new ceres::CauchyLoss(1.0);
    prior_block = problem.AddResidualBlock(MotionPriorResidual::Create(*prior, scale_px), loss, c.angle_axis, c.centre_mm);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) return;

  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = data_blocks;
  eval.apply_loss_function = false;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(eval, nullptr, &residuals, nullptr, &jacobian)) return;
  double ss = 0, ss_inliers = 0;
  int inliers = 0;
  for (std::size_t i = 0; i + 1 < residuals.size(); i += 2) {
    const double e2 = residuals[i] * residuals[i] + residuals[i + 1] * residuals[i + 1];
    ss += e2;
    if (e2 <= options.inlier_px * options.inlier_px) {
      ss_inliers += e2;
      ++inliers;
    }
  }
  c.cost = summary.final_cost;
  c.inliers = inliers;
  c.rms_px = inliers > 0 ? std::sqrt(ss_inliers / inliers) : std::sqrt(ss / std::max<std::size_t>(1, residuals.size() / 2));
  // J^T J from the sparse Jacobian (rows: residuals, columns: 3 rotation + 3 centre, then the dilations
  // unless they are held constant).
  constexpr int kN = 6 + kDilationClasses;
  using Square = Eigen::Matrix<double, kN, kN>;
  Square JtJ = Square::Zero();
  for (int r = 0; r < jacobian.num_rows; ++r) {
    Eigen::Matrix<double, kN, 1> row = Eigen::Matrix<double, kN, 1>::Zero();
    for (int k = jacobian.rows[r]; k < jacobian.rows[r + 1]; ++k)
      if (jacobian.cols[k] < kN) row[jacobian.cols[k]] = jacobian.values[k];
    JtJ += row * row.transpose();
  }
  const int dof = std::max(1, 2 * static_cast<int>(points.size()) - 6 - (dilated ? kDilationClasses : 0));
  const double sigma2 = std::max(ss_inliers, 1e-12) / dof;
  Square information = JtJ / sigma2;
  for (int k = 6; k < kN; ++k) {
    if (dilated) {
      information(k, k) += 1.0 / (options.dilation_sigma_px * options.dilation_sigma_px);
    } else {
      information.row(k).setZero();
      information.col(k).setZero();
      information(k, k) = 1.0;  // constant dilations: the pose's marginal is its own block
    }
  }
  if (prior_block) {
    eval.residual_blocks = {prior_block};
    if (!problem.Evaluate(eval, nullptr, &residuals, nullptr, &jacobian)) return;
    for (int r = 0; r < jacobian.num_rows; ++r) {
      Eigen::Matrix<double, 6, 1> row = Eigen::Matrix<double, 6, 1>::Zero();
      for (int k = jacobian.rows[r]; k < jacobian.rows[r + 1]; ++k)
        if (jacobian.cols[k] < 6) row[jacobian.cols[k]] = jacobian.values[k];
      information.topLeftCorner<6, 6>() += row * row.transpose() / (scale_px_of_prior * scale_px_of_prior);
    }
  }
  Eigen::FullPivLU<Square> lu(information);
  if (lu.rank() < kN) return;
  // From the angle-axis parameters to the room-frame increment of TrocarPose::covariance.
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Identity();
  B.topLeftCorner<3, 3>() = IncrementFromAngleAxis(c.angle_axis);
  c.covariance = B * lu.inverse().topLeftCorner<6, 6>() * B.transpose();
  c.ok = true;
}

}  // namespace

TrocarPose EstimatePlanarPose(const std::vector<PlanarCorrespondence>& points, const PinholeCamera& camera,
                              const PlanarPoseOptions& options, const std::optional<MotionPrior>& prior) {
  if (const std::string problem = options.Check(); !problem.empty()) throw std::invalid_argument("planar pose: " + problem);
  TrocarPose result;
  result.points = static_cast<int>(points.size());
  if (points.size() < 4) return result;
  for (const auto& p : points)
    if (std::abs(p.p_in_room.z()) > 1e-9) throw std::invalid_argument("planar pose: target points must lie on z = 0");

  std::vector<Candidate> candidates;
  auto add_start = [&](const Eigen::Isometry3d& room_from_camera) {
    Candidate c;
    const Eigen::AngleAxisd aa(room_from_camera.linear());
    for (int i = 0; i < 3; ++i) {
      c.angle_axis[i] = aa.angle() * aa.axis()[i];
      c.centre_mm[i] = room_from_camera.translation()[i];
    }
    Refine(c, points, camera, options, prior);
    if (c.ok) candidates.push_back(c);
  };
  if (prior) add_start(prior->predicted_room_from_camera);
  if (!prior || static_cast<int>(points.size()) < options.ambiguity_check_below_points) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> normalized;
    for (const auto& p : points) {
      object.emplace_back(p.p_in_room.x(), p.p_in_room.y(), 0.0);
      const Eigen::Vector2d n = camera.undistort_to_normalized(p.observed_px);
      normalized.emplace_back(n.x(), n.y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    try {
      cv::solvePnPGeneric(object, normalized, cv::Matx33d::eye(), cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
    } catch (const cv::Exception&) {
      rvecs.clear();  // collinear or otherwise degenerate layout
    }
    for (std::size_t k = 0; k < rvecs.size(); ++k) {
      // IPPE gives camera_from_room (r, t); the unknowns are room_from_camera's rotation and camera centre.
      cv::Matx33d Rcr;
      cv::Rodrigues(rvecs[k], Rcr);
      Eigen::Matrix3d camera_from_room;
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) camera_from_room(r, col) = Rcr(r, col);
      const cv::Vec3d t(tvecs[k]);
      Eigen::Isometry3d room_from_camera = Eigen::Isometry3d::Identity();
      room_from_camera.linear() = camera_from_room.transpose();
      room_from_camera.translation() = -(camera_from_room.transpose() * Eigen::Vector3d(t[0], t[1], t[2]));
      add_start(room_from_camera);
    }
  }
  if (candidates.empty()) return result;
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  const Candidate& best = candidates.front();
  result.status = PoseStatus::kOk;
  result.room_from_camera = ToIsometry(best.angle_axis, best.centre_mm);
  result.covariance = best.covariance;
  result.rms_px = best.rms_px;
  result.inliers = best.inliers;
  if (candidates.size() > 1) {
    const Candidate& other = candidates[1];
    const Eigen::Isometry3d other_pose = ToIsometry(other.angle_axis, other.centre_mm);
    // Both starts may refine into one minimum; only a second minimum at least a degree (or 10 mm) away
    // is a real alternative. Mirror solutions closer than that are the same pose for every consumer.
    const bool distinct = (other_pose.translation() - result.room_from_camera.translation()).norm() > 10.0 ||
                          Eigen::AngleAxisd(other_pose.linear().transpose() * result.room_from_camera.linear()).angle() >
                              M_PI / 180.0;
    if (distinct && other.cost <= options.ambiguity_cost_ratio * std::max(best.cost, 1e-9)) {
      result.alternative = other_pose;
      // With a prior the costs already include it: a close call means the data and the prior agree with
      // both, which is genuinely ambiguous; without one, the data alone could not decide.
      result.status = PoseStatus::kAmbiguous;
    }
  }
  return result;
}

}  // namespace st::vision
