#include "vision/geometry/pivot_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace st::vision {

std::optional<LinePivot> PointClosestToLines(const std::vector<Line3d>& lines, double min_spread) {
  if (lines.size() < 2) return std::nullopt;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<Eigen::Matrix3d> projectors;
  projectors.reserve(lines.size());
  for (const Line3d& l : lines) {
    const double n = l.dir.norm();
    if (!(n > 0) || !std::isfinite(n)) throw std::invalid_argument("PointClosestToLines: a line has a zero direction");
    const Eigen::Vector3d d = l.dir / n;
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    projectors.push_back(p);
    a += p;
    b += p * l.point;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a / static_cast<double>(lines.size()));
  LinePivot out;
  out.spread = eig.eigenvalues()(0);
  if (out.spread < min_spread) return std::nullopt;
  out.point = a.ldlt().solve(b);
  double sum = 0;
  for (size_t i = 0; i < lines.size(); ++i) sum += (projectors[i] * (out.point - lines[i].point)).squaredNorm();
  out.rms_distance = std::sqrt(sum / static_cast<double>(lines.size()));
  return out;
}

std::optional<PosePivot> PivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool) {
  const size_t n = world_from_tool.size();
  if (n < 3) return std::nullopt;
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (size_t i = 0; i < n; ++i) {
    a.block<3, 3>(3 * i, 0) = world_from_tool[i].linear();
    a.block<3, 3>(3 * i, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(3 * i) = -world_from_tool[i].translation();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-9);
  if (qr.rank() < 6) return std::nullopt;
  const Eigen::VectorXd x = qr.solve(b);
  PosePivot out;
  out.tip_in_tool = x.head<3>();
  out.pivot_in_world = x.tail<3>();
  double sum = 0;
  for (const auto& pose : world_from_tool) sum += (pose * out.tip_in_tool - out.pivot_in_world).squaredNorm();
  out.rms_residual = std::sqrt(sum / static_cast<double>(n));
  return out;
}

}  // namespace st::vision
