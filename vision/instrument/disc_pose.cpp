// Maths at the top of disc_pose.h.
#include "vision/instrument/disc_pose.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

// The disc's axis u and centre c in the camera frame for parameters p (maths at the top of disc_pose.h);
// rot and t are camera_from_trocar's. Written out by hand: a double matrix times a Jet vector needs no
// cast of the matrix to Jets.
template <typename T>
void AxisAndCentre(const T* p, const Eigen::Matrix3d& rot, const Eigen::Vector3d& t, Eigen::Matrix<T, 3, 1>* u,
                   Eigen::Matrix<T, 3, 1>* c) {
  using std::sqrt;
  using std::tan;
  const T ux = tan(p[0]), uy = tan(p[1]);
  const T inv_norm = T(1) / sqrt(ux * ux + uy * uy + T(1));
  const T u_t[3] = {ux * inv_norm, uy * inv_norm, inv_norm};
  for (int i = 0; i < 3; ++i) {
    (*u)[i] = rot(i, 0) * u_t[0] + rot(i, 1) * u_t[1] + rot(i, 2) * u_t[2];
    (*c)[i] = (*u)[i] * p[2] + t[i];
  }
}

// One rim ray's radial miss, in pixels at the disc's depth.
template <typename T>
T RimMiss(const Eigen::Vector2d& n, const Eigen::Matrix<T, 3, 1>& u, const Eigen::Matrix<T, 3, 1>& c, double r, double scale) {
  using std::sqrt;
  const T depth = c.dot(u) / (n.x() * u[0] + n.y() * u[1] + u[2]);
  const T qx = n.x() * depth - c[0], qy = n.y() * depth - c[1], qz = depth - c[2];
  return (sqrt(qx * qx + qy * qy + qz * qz + T(1e-12)) - T(r)) * T(scale);
}

// Every used ray's residual in one cost function: one residual block per ray made Ceres spend more time
// building the problem than solving its three unknowns, and the axis and centre are computed once per
// evaluation rather than once per ray. The robust loss then goes inside: the residual
// sign(r) sqrt(rho(r^2)) with Cauchy's rho(s) = b^2 log(1 + s / b^2) has the same cost, hence the same
// minimum, as Ceres's per-block CauchyLoss.
struct RimResiduals {
  std::vector<Eigen::Vector2d> rays;
  double radius = 0, scale = 0;
  Eigen::Matrix3d rot;
  Eigen::Vector3d t;
  double loss_scale = 0;  // 0: plain least squares
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    using std::log;
    using std::sqrt;
    Eigen::Matrix<T, 3, 1> u, c;
    AxisAndCentre(p, rot, t, &u, &c);
    for (size_t i = 0; i < rays.size(); ++i) {
      T r = RimMiss(rays[i], u, c, radius, scale);
      if (loss_scale > 0) {
        const T b2 = T(loss_scale * loss_scale);
        const T robust = sqrt(b2 * log(T(1) + r * r / b2) + T(1e-18));
        r = r < T(0) ? -robust : robust;
      }
      residual[i] = r;
    }
    return true;
  }
};

void Solve(const std::vector<Eigen::Vector2d>& rays, const std::vector<bool>& use, double r, const Eigen::Isometry3d& cft,
           double scale, const DiscPoseOptions& o, double* p, bool robust) {
  auto* functor = new RimResiduals;
  functor->loss_scale = robust ? o.loss_scale_px : 0.0;
  functor->radius = r;
  functor->scale = scale;
  functor->rot = cft.linear();
  functor->t = cft.translation();
  for (size_t i = 0; i < rays.size(); ++i)
    if (use[i]) functor->rays.push_back(rays[i]);
  const int n = static_cast<int>(functor->rays.size());
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RimResiduals, ceres::DYNAMIC, 3>(functor, n), nullptr, p);
  problem.SetParameterLowerBound(p, 0, -o.max_tilt_rad);
  problem.SetParameterUpperBound(p, 0, o.max_tilt_rad);
  problem.SetParameterLowerBound(p, 1, -o.max_tilt_rad);
  problem.SetParameterUpperBound(p, 1, o.max_tilt_rad);
  problem.SetParameterLowerBound(p, 2, 1.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
}

}  // namespace

std::string DiscPoseOptions::Check() const {
  if (!(max_tilt_rad > 0 && max_tilt_rad < 1.2)) return "max_tilt_rad must be in (0, 1.2)";
  if (!(loss_scale_px > 0)) return "loss_scale_px must be positive";
  if (!(outlier_px > 0)) return "outlier_px must be positive";
  if (max_iterations < 1) return "max_iterations must be at least 1";
  return "";
}

std::optional<DiscPoseFit> FitDiscPose(const std::vector<Eigen::Vector2d>& rim_rays, double edge_radius_mm,
                                       const Eigen::Isometry3d& camera_from_trocar,
                                       const Eigen::Vector3d& init_centre_in_camera, double focal_px,
                                       const DiscPoseOptions& options) {
  if (const std::string e = options.Check(); !e.empty()) throw std::invalid_argument("disc pose options: " + e);
  if (rim_rays.size() < 8 || !(edge_radius_mm > 0) || !(init_centre_in_camera.z() > 1)) return std::nullopt;
  const Eigen::Vector3d c_t = camera_from_trocar.inverse() * init_centre_in_camera;
  if (!(c_t.z() > 1)) return std::nullopt;
  double p[3] = {std::clamp(std::atan2(c_t.x(), c_t.z()), -options.max_tilt_rad, options.max_tilt_rad),
                 std::clamp(std::atan2(c_t.y(), c_t.z()), -options.max_tilt_rad, options.max_tilt_rad), c_t.norm()};
  const double scale = focal_px / init_centre_in_camera.z();
  // The robust solve, which finds the inliers and takes most iterations, runs on an even subsample of
  // at most kRobustRays rays; the final least-squares solve on every inlier starts at its answer and
  // converges in a few steps, so the accuracy is that of all the rays.
  constexpr size_t kRobustRays = 120;
  const size_t stride = (rim_rays.size() + kRobustRays - 1) / kRobustRays;
  std::vector<bool> use(rim_rays.size(), false);
  for (size_t i = 0; i < rim_rays.size(); i += stride) use[i] = true;
  Solve(rim_rays, use, edge_radius_mm, camera_from_trocar, scale, options, p, true);
  DiscPoseFit fit;
  Eigen::Vector3d u, c;
  auto residual = [&](size_t i) { return RimMiss(rim_rays[i], u, c, edge_radius_mm, scale); };
  AxisAndCentre(p, camera_from_trocar.linear(), camera_from_trocar.translation(), &u, &c);
  for (size_t i = 0; i < rim_rays.size(); ++i) use[i] = std::abs(residual(i)) < options.outlier_px;
  if (std::count(use.begin(), use.end(), true) < 8) return std::nullopt;
  Solve(rim_rays, use, edge_radius_mm, camera_from_trocar, scale, options, p, false);
  AxisAndCentre(p, camera_from_trocar.linear(), camera_from_trocar.translation(), &u, &c);
  double sum2 = 0;
  fit.inlier.assign(rim_rays.size(), false);
  for (size_t i = 0; i < rim_rays.size(); ++i) {
    const double r = residual(i);
    if (std::abs(r) < options.outlier_px) {
      fit.inlier[i] = true;
      ++fit.inliers;
      sum2 += r * r;
    }
  }
  if (fit.inliers < 8 || !std::isfinite(p[2])) return std::nullopt;
  fit.tilt_x_rad = p[0];
  fit.tilt_y_rad = p[1];
  fit.s_mm = p[2];
  fit.rms_px = std::sqrt(sum2 / fit.inliers);
  return fit;
}

}  // namespace st::vision
