#include "vision/endoscope/shaft_pose_3d.h"

#include <Eigen/Dense>
#include <cmath>

namespace st::vision {

Eigen::Vector3d TangentPlaneNormal(const PinholeCamera& camera, const ImageLine& line, const Eigen::Vector2d& inside_px,
                                   double half_span_px) {
  constexpr int kSamples = 9;
  Eigen::Matrix<double, kSamples, 3> rays;
  for (int i = 0; i < kSamples; ++i) {
    const double t = -half_span_px + 2.0 * half_span_px * i / (kSamples - 1);
    rays.row(i) = camera.ray(line.point_px + t * line.dir).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, kSamples, 3>> svd(rays, Eigen::ComputeFullV);
  Eigen::Vector3d n = svd.matrixV().col(2).normalized();
  if (n.dot(camera.ray(inside_px)) < 0) n = -n;
  return n;
}

std::optional<Eigen::Vector3d> ClosestPointOnLineToRay(const Eigen::Vector3d& p, const Eigen::Vector3d& e,
                                                       const Eigen::Vector3d& r) {
  // Minimise |p + s e - t r|^2 over s, t.
  const double a = e.dot(e), b = e.dot(r), c = r.dot(r), d = e.dot(p), f = r.dot(p);
  const double den = a * c - b * b;
  if (std::abs(den) < 1e-12 * a * c) return std::nullopt;
  const double s = (b * f - c * d) / den;
  return p + s * e;
}

std::optional<ShaftPose3d> ShaftPoseFromBorders(const PinholeCamera& camera, const ImageLine& border0,
                                                const ImageLine& border1, const Eigen::Vector2d& inside_px,
                                                const Eigen::Vector2d& handle_dir_px, const Eigen::Vector2d& tip_px,
                                                double shaft_radius_mm) {
  const double span = 0.25 * std::max(camera.width, camera.height);
  // Sample each border around the point nearest the shaft's inside point so both use the same stretch.
  auto centred = [&](const ImageLine& l) {
    ImageLine c = l;
    c.point_px = l.point_px + (inside_px - l.point_px).dot(l.dir) * l.dir;
    return c;
  };
  const Eigen::Vector3d n0 = TangentPlaneNormal(camera, centred(border0), inside_px, span);
  const Eigen::Vector3d n1 = TangentPlaneNormal(camera, centred(border1), inside_px, span);
  Eigen::Vector3d e = n0.cross(n1);
  if (e.norm() < 1e-6) return std::nullopt;
  e.normalize();
  Eigen::Matrix3d a;
  a.row(0) = n0.transpose();
  a.row(1) = n1.transpose();
  a.row(2) = e.transpose();
  const Eigen::Vector3d p = a.colPivHouseholderQr().solve(Eigen::Vector3d(shaft_radius_mm, shaft_radius_mm, 0.0));
  if (!(p.z() > 0) || !p.allFinite()) return std::nullopt;
  // Orient e like the image direction from tip to handle.
  const double step = 0.05 * p.norm();
  const Eigen::Vector3d ahead = p + step * e;
  if (ahead.z() > 0 && (camera.project(ahead) - camera.project(p)).dot(handle_dir_px) < 0) e = -e;
  if (ahead.z() <= 0 && (camera.project(Eigen::Vector3d(p - step * e)) - camera.project(p)).dot(handle_dir_px) > 0) e = -e;
  const auto tip = ClosestPointOnLineToRay(p, e, camera.ray(tip_px));
  if (!tip || !(tip->z() > 0)) return std::nullopt;
  return ShaftPose3d{p, e, *tip};
}

void AddShaftPose3d(const PinholeCamera& camera, double shaft_radius_mm, InstrumentTrack& track) {
  const auto pose = ShaftPoseFromBorders(camera, track.borders[0], track.borders[1], track.axis.point_px, track.axis.dir,
                                         track.tip_px, shaft_radius_mm);
  if (!pose) return;
  track.axis_point_in_camera_mm = pose->axis_point_in_camera_mm;
  track.axis_dir_in_camera = pose->axis_dir_in_camera;
  track.tip_in_camera_mm = pose->tip_in_camera_mm;
}

}  // namespace st::vision
