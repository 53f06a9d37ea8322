#include "vision/segmentation/shape_prior.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

// Clips p0 + s (p1 - p0), s in [0, 1], to the half-spaces a.p >= 0 (Liang-Barsky); false when empty.
bool Clip(const std::vector<Eigen::Vector4d>& planes, Eigen::Vector3d& p0, Eigen::Vector3d& p1) {
  double s0 = 0, s1 = 1;
  const Eigen::Vector3d e = p1 - p0;
  for (const auto& a : planes) {
    const double f0 = a.head<3>().dot(p0) + a.w(), de = a.head<3>().dot(e);
    if (std::abs(de) < 1e-12) {
      if (f0 < 0) return false;
      continue;
    }
    const double s = -f0 / de;
    if (de > 0) s0 = std::max(s0, s);
    else s1 = std::min(s1, s);
    if (s0 > s1) return false;
  }
  const Eigen::Vector3d a = p0 + s0 * e, b = p0 + s1 * e;
  p0 = a;
  p1 = b;
  return true;
}

void DrawCapsule(cv::Mat& mask, const PinholeCamera& camera, const std::vector<Eigen::Vector4d>& planes, Eigen::Vector3d p0,
                 Eigen::Vector3d p1, double radius_mm, double max_piece_px) {
  if (!Clip(planes, p0, p1)) return;
  constexpr int kShift = 4;  // sub-pixel vertices for the OpenCV fill
  constexpr double kOne = 1 << kShift;
  const Eigen::Vector2d a = camera.project(p0), b = camera.project(p1);
  const int pieces = std::clamp(static_cast<int>(std::ceil((b - a).norm() / max_piece_px)), 1, 200);
  Eigen::Vector2d prev_px = a;
  double prev_r = camera.fx * radius_mm / p0.z();
  // OpenCV's fills include every pixel their outline touches; half a pixel less radius puts the edge where
  // a pixel centre's coverage crosses one half, as the renderer's masks have it.
  auto disc = [&](const Eigen::Vector2d& c, double r) {
    r = std::max(0.0, r - 0.5);
    cv::circle(mask, cv::Point(static_cast<int>(std::lround(c.x() * kOne)), static_cast<int>(std::lround(c.y() * kOne))),
               static_cast<int>(std::lround(r * kOne)), cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
  };
  disc(prev_px, prev_r);
  for (int k = 1; k <= pieces; ++k) {
    const Eigen::Vector3d p = p0 + (p1 - p0) * (static_cast<double>(k) / pieces);
    const Eigen::Vector2d px = camera.project(p);
    const double r = camera.fx * radius_mm / p.z();
    const Eigen::Vector2d dir = px - prev_px;
    if (dir.norm() > 1e-9) {
      const Eigen::Vector2d n = Eigen::Vector2d(-dir.y(), dir.x()).normalized();
      const double r0 = std::max(0.0, prev_r - 0.5), r1 = std::max(0.0, r - 0.5);
      const Eigen::Vector2d q[4] = {prev_px + r0 * n, px + r1 * n, px - r1 * n, prev_px - r0 * n};
      cv::Point poly[4];
      for (int i = 0; i < 4; ++i) poly[i] = cv::Point(static_cast<int>(std::lround(q[i].x() * kOne)), static_cast<int>(std::lround(q[i].y() * kOne)));
      cv::fillConvexPoly(mask, poly, 4, cv::Scalar(255), cv::LINE_8, kShift);
    }
    disc(px, r);
    prev_px = px;
    prev_r = r;
  }
}

}  // namespace

std::string InstrumentPrior::Check() const {
  if (!tip_in_camera.allFinite() || !axis_in_camera.allFinite() || axis_in_camera.norm() < 1e-9) return "tip and axis must be finite, axis non-zero";
  if (!(shaft_diameter_mm > 0.5 && shaft_diameter_mm < 20)) return "shaft_diameter_mm must be in (0.5, 20)";
  if (!(jaw_length_mm >= 0 && jaw_length_mm < 40)) return "jaw_length_mm must be in [0, 40)";
  if (!(jaw_opening_rad >= 0 && jaw_opening_rad < 1.6)) return "jaw_opening_rad must be in [0, 1.6)";
  if (!std::isfinite(roll_rad)) return "roll_rad must be finite";
  return "";
}

std::string ShapePriorOptions::Check() const {
  if (!(shaft_length_mm > 1)) return "shaft_length_mm must be > 1";
  if (!(jaw_radius_fraction >= 0 && jaw_radius_fraction <= 1.5)) return "jaw_radius_fraction must be in [0, 1.5]";
  if (!(near_mm > 0.1)) return "near_mm must be > 0.1";
  if (!(max_piece_px >= 2)) return "max_piece_px must be >= 2";
  return "";
}

cv::Mat ProjectShapePrior(const PinholeCamera& camera, const InstrumentPrior& prior, const ShapePriorOptions& options) {
  if (auto e = camera.Check(); !e.empty()) throw std::invalid_argument("shape prior camera: " + e);
  if (auto e = prior.Check(); !e.empty()) throw std::invalid_argument("shape prior: " + e);
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("shape prior options: " + e);
  cv::Mat mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  // Half-spaces: in front of the near plane, and within half an image beyond each border (u = fx x / z + cx).
  const double mu = 0.5 * camera.width, mv = 0.5 * camera.height;
  const std::vector<Eigen::Vector4d> planes = {
      {0, 0, 1, -options.near_mm},
      {camera.fx, 0, camera.cx + mu, 0},
      {-camera.fx, 0, camera.width - camera.cx + mu, 0},
      {0, camera.fy, camera.cy + mv, 0},
      {0, -camera.fy, camera.height - camera.cy + mv, 0},
  };
  const Eigen::Vector3d a = prior.axis_in_camera.normalized();
  Eigen::Vector3d side = a.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-6) side = a.cross(Eigen::Vector3d::UnitX());
  side.normalize();
  const Eigen::Vector3d jaw_dir = Eigen::AngleAxisd(prior.roll_rad, a) * side;
  const double rho = 0.5 * prior.shaft_diameter_mm;
  const Eigen::Vector3d joint = prior.tip_in_camera + prior.jaw_length_mm * std::cos(0.5 * prior.jaw_opening_rad) * a;
  DrawCapsule(mask, camera, planes, joint, joint + options.shaft_length_mm * a, rho, options.max_piece_px);
  if (options.jaw_radius_fraction > 0 && prior.jaw_length_mm > 0)
    for (int sgn : {-1, 1}) {
      const Eigen::Vector3d jaw_tip = prior.tip_in_camera + sgn * prior.jaw_length_mm * std::sin(0.5 * prior.jaw_opening_rad) * jaw_dir;
      DrawCapsule(mask, camera, planes, joint, jaw_tip, options.jaw_radius_fraction * rho, options.max_piece_px);
    }
  return mask;
}

}  // namespace st::vision
