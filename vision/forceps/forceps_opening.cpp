#include "vision/forceps/forceps_opening.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "vision/forceps/forceps_truth.h"

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bilinear sample of the profile channel: R - G of BGR, or the grey level; -1e9 outside the image.
double Sample(const cv::Mat& image, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  if (x < 0 || y < 0 || x + 1 >= image.cols || y + 1 >= image.rows) return -1e9;
  const double fx = p.x() - x, fy = p.y() - y;
  const bool colour = image.channels() == 3;
  const auto g = [&](int u, int v) {
    if (!colour) return static_cast<double>(image.at<uchar>(v, u));
    const cv::Vec3b c = image.at<cv::Vec3b>(v, u);
    return static_cast<double>(c[2]) - static_cast<double>(c[1]);
  };
  return (1 - fy) * ((1 - fx) * g(x, y) + fx * g(x + 1, y)) + fy * ((1 - fx) * g(x, y + 1) + fx * g(x + 1, y + 1));
}

using Params = Eigen::Matrix<double, 7, 1>;  // J (3), azimuth, elevation, roll, opening
using Residuals = Eigen::Matrix<double, 9, 1>;

Eigen::Vector3d Axis(const Params& x) {
  return {std::cos(x[4]) * std::cos(x[3]), std::cos(x[4]) * std::sin(x[3]), std::sin(x[4])};
}

}  // namespace

std::string ForcepsOpeningOptions::Check() const {
  if (!(jaw_length_mm > 1 && shaft_radius_mm > 0.2)) return "jaw_length_mm and shaft_radius_mm must be positive";
  if (!(max_half_width_px > 3)) return "max_half_width_px must exceed 3";
  if (iterations < 1) return "iterations must be positive";
  if (!(opening_prior_px_per_rad >= 0)) return "opening_prior_px_per_rad must not be negative";
  if (!(equal_fit_rms_px >= 0)) return "equal_fit_rms_px must not be negative";
  return "";
}

std::optional<ShaftWidth> MeasureShaftWidth(const cv::Mat& image, const PartPoints& parts, double max_half_width_px) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8U)) throw std::invalid_argument("shaft width: the image must be 8-bit BGR or grey");
  const Eigen::Vector2d cs = parts.shaft - parts.joint;
  if (cs.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector2d u = cs.normalized(), n(-u.y(), u.x());
  const double jaw = std::max((parts.left - parts.joint).norm(), (parts.right - parts.joint).norm());
  std::vector<ShaftWidth> widths;
  const int half = static_cast<int>(max_half_width_px);
  std::vector<double> profile(static_cast<size_t>(2 * half + 1));
  for (double along : {1.0, 1.2, 1.4}) {
    const Eigen::Vector2d q = parts.joint + along * jaw * u;
    bool ok = true;
    for (int o = -half; o <= half && ok; ++o) {
      // Three samples along the shaft smooth the texture of what lies beside it.
      double s = 0;
      for (int a = -1; a <= 1; ++a) {
        const double v = Sample(image, q + o * n + 2.0 * a * u);
        if (v < -1e8) ok = false;
        s += v;
      }
      profile[static_cast<size_t>(o + half)] = s / 3.0;
    }
    if (!ok) continue;
    // The strongest step on each side of the centre line, at least 2 px from it.
    std::vector<double> step(profile.size(), 0.0);
    for (int o = -half + 1; o < half; ++o)
      step[static_cast<size_t>(o + half)] = std::abs(profile[static_cast<size_t>(o + half + 1)] - profile[static_cast<size_t>(o + half - 1)]);
    double best[2] = {0, 0}, at[2] = {0, 0};
    for (int o = -half + 2; o < half - 1; ++o) {
      const double g = step[static_cast<size_t>(o + half)];
      const int side = o < 0 ? 0 : 1;
      if (std::abs(o) < 2 || g <= best[side]) continue;
      // Parabolic peak of the step for sub-pixel edges.
      const double gm = step[static_cast<size_t>(o + half - 1)], gp = step[static_cast<size_t>(o + half + 1)];
      const double den = gm - 2 * g + gp;
      best[side] = g;
      at[side] = o + (den < -1e-9 ? 0.5 * (gm - gp) / den : 0.0);
    }
    if (best[0] > 4 && best[1] > 4) widths.push_back({at[1] - at[0], q + 0.5 * (at[0] + at[1]) * n});
  }
  if (widths.empty()) return std::nullopt;
  std::sort(widths.begin(), widths.end(), [](const ShaftWidth& a, const ShaftWidth& b) { return a.width_px < b.width_px; });
  return widths[widths.size() / 2];
}

std::optional<ForcepsOpening> FitForcepsOpening(const cv::Mat& image, const PinholeCamera& camera, const PartPoints& parts,
                                                const ForcepsOpeningOptions& options, const std::optional<double>& previous_opening_rad) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("forceps opening: " + e);
  const auto width = MeasureShaftWidth(image, parts, options.max_half_width_px);
  if (!width || width->width_px < 2) return std::nullopt;
  const double L = options.jaw_length_mm;
  auto residuals = [&](const Params& x) {
    Residuals r = Residuals::Constant(1e3);
    const Eigen::Vector3d J = x.head<3>(), a = Axis(x);
    const double t = std::abs(x[6]);
    const ForcepsGeometry g = JawGeometry(J - L * std::cos(0.5 * t) * a, a, L, t, x[5]);
    const Eigen::Vector3d far = J + 20.0 * a;
    if (J.z() < 1 || g.jaw_tip[0].z() < 1 || g.jaw_tip[1].z() < 1 || far.z() < 1) return r;
    r.segment<2>(0) = camera.project(J) - parts.joint;
    r.segment<2>(2) = camera.project(g.jaw_tip[0]) - parts.left;
    r.segment<2>(4) = camera.project(g.jaw_tip[1]) - parts.right;
    const Eigen::Vector2d p0 = camera.project(J), p1 = camera.project(far);
    const Eigen::Vector2d dir = (p1 - p0).normalized();
    r[6] = dir.x() * (parts.shaft.y() - p0.y()) - dir.y() * (parts.shaft.x() - p0.x());
    // The axis point projecting nearest the measurement, by the image scale of the axis near the joint.
    const Eigen::Vector2d unit = camera.project(Eigen::Vector3d(J + a)) - p0;
    const double s = std::max(0.0, (width->at_px - p0).dot(unit) / std::max(1e-6, unit.squaredNorm()));
    const Eigen::Vector3d P = J + s * a;
    if (P.z() < 1) return r;
    const Eigen::Vector3d n = a.cross(P).normalized();
    const Eigen::Vector3d e0 = P + options.shaft_radius_mm * n, e1 = P - options.shaft_radius_mm * n;
    if (e0.z() < 1 || e1.z() < 1) return r;
    r[7] = (camera.project(e0) - camera.project(e1)).norm() - width->width_px;
    r[8] = options.opening_prior_px_per_rad * t;
    return r;
  };
  // Starts: depth from the measured width, axis along the image direction joint -> shaft, tilted towards or
  // away from the camera, four rolls, the opening from the image angle.
  const double z0 = camera.fx * 2.0 * options.shaft_radius_mm / width->width_px;
  const Eigen::Vector3d ray = camera.ray(parts.joint);
  const Eigen::Vector2d d = parts.shaft - parts.joint;
  const double image_angle = std::abs(PartAngles(parts)[1] - PartAngles(parts)[0]);
  std::vector<ForcepsOpening> fits;
  for (double elevation : {-0.5, 0.5})
    for (int roll = 0; roll < 4; ++roll) {
      Params x;
      x.head<3>() = ray * (z0 / ray.z());
      x[3] = std::atan2(d.y(), d.x());
      x[4] = elevation;
      x[5] = roll * 0.5 * kPi;
      x[6] = std::clamp(image_angle, 0.05, 1.5);
      double lambda = 1e-2;
      Residuals r = residuals(x);
      double cost = r.squaredNorm();
      for (int it = 0; it < options.iterations; ++it) {
        Eigen::Matrix<double, 9, 7> jac;
        for (int k = 0; k < 7; ++k) {
          Params xh = x;
          const double h = k < 3 ? 1e-3 : 1e-5;
          xh[k] += h;
          jac.col(k) = (residuals(xh) - r) / h;
        }
        const Eigen::Matrix<double, 7, 7> jtj = jac.transpose() * jac;
        const Params g = jac.transpose() * r;
        bool improved = false;
        for (int tries = 0; tries < 6 && !improved; ++tries) {
          Eigen::Matrix<double, 7, 7> a = jtj;
          a.diagonal() += lambda * (jtj.diagonal().array() + 1e-6).matrix();
          const Params step = a.ldlt().solve(-g);
          const Params xn = x + step;
          const Residuals rn = residuals(xn);
          if (rn.squaredNorm() < cost) {
            x = xn, r = rn, cost = rn.squaredNorm(), lambda *= 0.3, improved = true;
          } else {
            lambda *= 10;
          }
        }
        if (!improved) break;
      }
      ForcepsOpening o;
      o.opening_rad = std::min(std::abs(x[6]), kPi);
      o.rms_px = std::sqrt(cost / 9.0);
      o.shaft_width_px = width->width_px;
      o.joint_in_camera = x.head<3>();
      o.axis_in_camera = Axis(x);
      fits.push_back(o);
    }
  const auto least = std::min_element(fits.begin(), fits.end(), [](const ForcepsOpening& a, const ForcepsOpening& b) { return a.rms_px < b.rms_px; });
  if (!previous_opening_rad) return *least;
  const ForcepsOpening* best = &*least;
  for (const auto& f : fits)
    if (f.rms_px <= least->rms_px + options.equal_fit_rms_px &&
        std::abs(f.opening_rad - *previous_opening_rad) < std::abs(best->opening_rad - *previous_opening_rad))
      best = &f;
  return *best;
}

}  // namespace st::vision
