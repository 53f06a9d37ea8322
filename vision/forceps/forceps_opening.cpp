#include "vision/forceps/forceps_opening.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "vision/forceps/forceps_truth.h"
#include "vision/forceps/shaft_axis.h"

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Params = Eigen::Matrix<double, 7, 1>;  // J (3), azimuth, elevation, roll, opening
using AxisParams = Eigen::Matrix<double, 3, 1>;  // joint along the fixed axis, roll, opening

Eigen::Vector3d Axis(const Params& x) {
  return {std::cos(x[4]) * std::cos(x[3]), std::cos(x[4]) * std::sin(x[3]), std::sin(x[4])};
}

// Levenberg-Marquardt with a forward-difference Jacobian from x (steps h(k)); returns the final squared cost.
template <int N, typename Residuals, typename Step>
double Minimise(Eigen::Matrix<double, N, 1>& x, const Residuals& residuals, int iterations, const Step& h) {
  using Vec = Eigen::Matrix<double, N, 1>;
  double lambda = 1e-2;
  Eigen::VectorXd r = residuals(x);
  double cost = r.squaredNorm();
  Eigen::MatrixXd jac(r.size(), N);
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < N; ++k) {
      Vec xh = x;
      xh[k] += h(k);
      jac.col(k) = (residuals(xh) - r) / h(k);
    }
    const Eigen::Matrix<double, N, N> jtj = jac.transpose() * jac;
    const Vec g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, N, N> a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-6).matrix();
      const Vec xn = x + a.ldlt().solve(-g);
      const Eigen::VectorXd rn = residuals(xn);
      if (rn.squaredNorm() < cost) {
        x = xn, r = rn, cost = rn.squaredNorm(), lambda *= 0.3, improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return cost;
}

// The r_t residual above, px.
double OpeningPrior(const ForcepsOpeningOptions& o, double t) {
  return o.opening_prior_px_per_rad * t + o.beyond_max_px_per_rad * std::max(0.0, t - o.max_opening_rad);
}

}  // namespace

std::string ForcepsOpeningOptions::Check() const {
  if (!(jaw_length_mm > 1)) return "jaw_length_mm must exceed 1";
  if (auto e = shaft.Check(); !e.empty()) return "shaft: " + e;
  if (!(edge_weight > 0)) return "edge_weight must be positive";
  if (iterations < 1) return "iterations must be positive";
  if (!(opening_prior_px_per_rad >= 0)) return "opening_prior_px_per_rad must not be negative";
  if (!(max_opening_rad > 0 && max_opening_rad < kPi && beyond_max_px_per_rad >= 0))
    return "max_opening_rad must be in (0, pi) and beyond_max_px_per_rad not negative";
  if (!(equal_fit_rms_px >= 0)) return "equal_fit_rms_px must not be negative";
  return "";
}

std::optional<ShaftWidth> MeasureShaftWidth(const cv::Mat& image, const PartPoints& parts, double max_half_width_px, double clevis_jaws) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8U)) throw std::invalid_argument("shaft width: the image must be 8-bit BGR or grey");
  const Eigen::Vector2d cs = parts.shaft - parts.joint;
  if (cs.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector2d u = cs.normalized(), n(-u.y(), u.x());
  const double jaw = std::max((parts.left - parts.joint).norm(), (parts.right - parts.joint).norm());
  std::vector<ShaftWidth> widths;
  for (double along : {1.0, 1.2, 1.4}) {
    const Eigen::Vector2d q = parts.joint + (along + clevis_jaws) * jaw * u;
    if (const auto at = ShaftProfileEdges(image, q, u, n, static_cast<int>(max_half_width_px), 4.0))
      widths.push_back({at->y() - at->x(), q + 0.5 * (at->x() + at->y()) * n});
  }
  if (widths.empty()) return std::nullopt;
  std::sort(widths.begin(), widths.end(), [](const ShaftWidth& a, const ShaftWidth& b) { return a.width_px < b.width_px; });
  return widths[widths.size() / 2];
}

std::optional<ForcepsOpening> FitForcepsOpening(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts,
                                                const ForcepsOpeningOptions& options, const std::optional<double>& previous_opening_rad) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps opening: " + e);
  const double L = options.jaw_length_mm, radius = options.shaft.shaft_radius_mm;
  const auto shaft_axis = MeasureShaftAxis(image, camera, parts, options.shaft);
  const auto width = shaft_axis ? std::nullopt : MeasureShaftWidth(image, parts, options.shaft.max_half_width_px, options.shaft.clevis_jaws);
  if (!shaft_axis && (!width || width->width_px < 2)) return std::nullopt;
  // Edge points as homogeneous normalised image points, per side.
  std::vector<Eigen::Vector3d> edge_points[2];
  if (shaft_axis)
    for (int k = 0; k < 2; ++k)
      for (const auto& p : shaft_axis->edges.side_px[k]) edge_points[k].push_back(camera.undistort_to_normalized(p).homogeneous());
  const int n_edges = static_cast<int>(edge_points[0].size() + edge_points[1].size());
  const int n_res = 6 + (shaft_axis ? n_edges : 2) + 1;
  auto residuals = [&](const Params& x) {
    Eigen::VectorXd r = Eigen::VectorXd::Constant(n_res, 1e3);
    const Eigen::Vector3d J = x.head<3>(), a = Axis(x);
    const double t = std::abs(x[6]);
    const ForcepsGeometry g = JawGeometry(J - L * std::cos(0.5 * t) * a, a, L, t, x[5]);
    const Eigen::Vector3d far = J + 20.0 * a;
    if (J.z() < 1 || g.jaw_tip[0].z() < 1 || g.jaw_tip[1].z() < 1 || far.z() < 1) return r;
    r.segment<2>(0) = camera.project(J) - parts.joint;
    r.segment<2>(2) = camera.project(g.jaw_tip[0]) - parts.left;
    r.segment<2>(4) = camera.project(g.jaw_tip[1]) - parts.right;
    int i = 6;
    if (shaft_axis) {
      for (int k = 0; k < 2; ++k) {
        const auto n = TangentPlaneNormal(J, a, radius, shaft_axis->normal_in_camera[k]);
        if (!n) return r;
        const double scale = options.edge_weight * camera.fx / n->head<2>().norm();
        for (const auto& e : edge_points[k]) r[i++] = scale * n->dot(e);
      }
    } else {
      const Eigen::Vector2d p0 = camera.project(J), p1 = camera.project(far);
      const Eigen::Vector2d dir = (p1 - p0).normalized();
      r[i++] = dir.x() * (parts.shaft.y() - p0.y()) - dir.y() * (parts.shaft.x() - p0.x());
      // The axis point projecting nearest the measurement, by the image scale of the axis near the joint.
      const Eigen::Vector2d unit = camera.project(Eigen::Vector3d(J + a)) - p0;
      const double s = std::max(0.0, (width->at_px - p0).dot(unit) / std::max(1e-6, unit.squaredNorm()));
      const Eigen::Vector3d P = J + s * a;
      if (P.z() < 1) return r;
      const Eigen::Vector3d n = a.cross(P).normalized();
      const Eigen::Vector3d e0 = P + radius * n, e1 = P - radius * n;
      if (e0.z() < 1 || e1.z() < 1) return r;
      r[i++] = (camera.project(e0) - camera.project(e1)).norm() - width->width_px;
    }
    r[i] = OpeningPrior(options, t);
    return r;
  };
  // Starts: the axis from the edges (else from the image direction joint -> shaft, tilted towards or away
  // from the camera, at the depth of the width), the joint on it, four rolls, the opening from the image angle.
  const Eigen::Vector3d ray = camera.ray(parts.joint);
  const double image_angle = std::abs(PartAngles(parts)[1] - PartAngles(parts)[0]);
  std::vector<Params> starts;
  if (shaft_axis) {
    const Eigen::Vector3d a = shaft_axis->axis_in_camera;
    Params x;
    x.head<3>() = AxisPointNearestRay(*shaft_axis, ray);
    x[3] = std::atan2(a.y(), a.x());
    x[4] = std::asin(std::clamp(a.z(), -1.0, 1.0));
    starts.push_back(x);
  } else {
    const double z0 = camera.fx * 2.0 * radius / width->width_px;
    const Eigen::Vector2d d = parts.shaft - parts.joint;
    for (double elevation : {-0.5, 0.5}) {
      Params x;
      x.head<3>() = ray * (z0 / ray.z());
      x[3] = std::atan2(d.y(), d.x());
      x[4] = elevation;
      starts.push_back(x);
    }
  }
  std::vector<ForcepsOpening> fits;
  std::vector<double> costs;  // the whole fit's, edges and prior included: what the starts are compared by
  for (const Params& axis_start : starts)
    for (int roll = 0; roll < 4; ++roll) {
      Params x = axis_start;
      x[5] = roll * 0.5 * kPi;
      x[6] = std::clamp(image_angle, 0.05, 1.5);
      costs.push_back(Minimise<7>(x, residuals, options.iterations, [](int k) { return k < 3 ? 1e-3 : 1e-5; }));
      const Eigen::VectorXd r = residuals(x);
      ForcepsOpening o;
      o.opening_rad = std::min(std::abs(x[6]), kPi);
      o.rms_px = std::sqrt(r.head<6>().squaredNorm() / 6.0);
      o.edge_rms_px = shaft_axis && n_edges > 0 ? std::sqrt(r.segment(6, n_edges).squaredNorm() / n_edges) / options.edge_weight : 0.0;
      o.axis_from_edges = shaft_axis.has_value();
      o.shaft_width_px = shaft_axis ? shaft_axis->edges.width_px : width->width_px;
      o.joint_in_camera = x.head<3>();
      o.axis_in_camera = Axis(x);
      o.roll_rad = x[5];
      const double t = std::abs(x[6]);
      const ForcepsGeometry g = JawGeometry(o.joint_in_camera - L * std::cos(0.5 * t) * o.axis_in_camera, o.axis_in_camera, L, t, x[5]);
      if (g.jaw_tip[0].z() > 1 && g.jaw_tip[1].z() > 1) o.tip_px[0] = camera.project(g.jaw_tip[0]), o.tip_px[1] = camera.project(g.jaw_tip[1]);
      fits.push_back(o);
    }
  const size_t least = static_cast<size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
  if (!previous_opening_rad) return fits[least];
  // Equal fits: whole-fit rms within equal_fit_rms_px of the least.
  const auto rms = [&](size_t k) { return std::sqrt(costs[k] / n_res); };
  size_t best = least;
  for (size_t k = 0; k < fits.size(); ++k)
    if (rms(k) <= rms(least) + options.equal_fit_rms_px &&
        std::abs(fits[k].opening_rad - *previous_opening_rad) < std::abs(fits[best].opening_rad - *previous_opening_rad))
      best = k;
  return fits[best];
}

std::optional<JawModelFit> FitJawModelOnAxis(const PinholeCamera& camera, const ShaftAxis& axis, const PartPoints& parts,
                                             const ForcepsOpeningOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps opening: " + e);
  const double L = options.jaw_length_mm;
  const Eigen::Vector3d a = axis.axis_in_camera, J0 = AxisPointNearestRay(axis, camera.ray(parts.joint));
  if (J0.z() < 1) return std::nullopt;
  auto residuals = [&](const AxisParams& x) {
    Eigen::VectorXd r = Eigen::VectorXd::Constant(7, 1e3);
    const Eigen::Vector3d J = J0 + x[0] * a;
    const double t = std::abs(x[2]);
    const ForcepsGeometry g = JawGeometry(J - L * std::cos(0.5 * t) * a, a, L, t, x[1]);
    if (J.z() < 1 || g.jaw_tip[0].z() < 1 || g.jaw_tip[1].z() < 1) return r;
    r.segment<2>(0) = camera.project(J) - parts.joint;
    r.segment<2>(2) = camera.project(g.jaw_tip[0]) - parts.left;
    r.segment<2>(4) = camera.project(g.jaw_tip[1]) - parts.right;
    r[6] = OpeningPrior(options, t);
    return r;
  };
  const double image_angle = std::abs(PartAngles(parts)[1] - PartAngles(parts)[0]);
  std::optional<JawModelFit> best;
  double best_cost = 1e300;
  for (int roll = 0; roll < 4; ++roll) {
    AxisParams x(0.0, roll * 0.5 * kPi, std::clamp(image_angle, 0.05, 1.5));
    const double cost = Minimise<3>(x, residuals, options.iterations, [](int k) { return k == 0 ? 1e-3 : 1e-5; });
    if (cost >= best_cost) continue;
    best_cost = cost;
    const Eigen::VectorXd r = residuals(x);
    best = JawModelFit{std::sqrt(r.head<6>().squaredNorm() / 6.0), J0 + x[0] * a, std::min(std::abs(x[2]), kPi)};
  }
  return best;
}

}  // namespace st::vision
