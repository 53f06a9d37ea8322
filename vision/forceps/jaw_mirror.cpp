#include "vision/forceps/jaw_mirror.h"

#include <cmath>

namespace st::vision {

std::vector<Eigen::Vector2d> MirrorTipPx(const PinholeCamera& camera, const Eigen::Vector3d& J, const Eigen::Vector3d& a, double L,
                                         const Eigen::Vector2d& tip_px, double max_opening_rad) {
  const Eigen::Vector3d r = camera.ray(tip_px);
  const double rj = r.dot(J), disc = rj * rj - J.squaredNorm() + L * L;
  std::vector<double> depths;
  if (disc > 0) depths = {rj - std::sqrt(disc), rj + std::sqrt(disc)};
  else depths = {rj};
  std::vector<Eigen::Vector2d> out;
  const double min_cos = std::cos(0.5 * max_opening_rad);
  for (double q : depths) {
    const Eigen::Vector3d T1 = q * r;
    const double c = -(T1 - J).dot(a) / L;
    if (q < 1 || c < min_cos) continue;
    const Eigen::Vector3d T2 = 2.0 * (J - L * c * a) - T1;
    if (T2.z() < 1) continue;
    out.push_back(camera.project(T2));
  }
  return out;
}

}  // namespace st::vision
