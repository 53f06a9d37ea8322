#include "vision/geometry/pivot_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

std::optional<PosePivot> PivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool,
                                          const std::vector<Eigen::Matrix<double, 6, 6>>& covariances) {
  if (covariances.size() != world_from_tool.size())
    throw std::invalid_argument("pivot calibration: " + std::to_string(covariances.size()) + " covariances for " +
                                std::to_string(world_from_tool.size()) + " poses");
  std::optional<PosePivot> fit = PivotCalibration(world_from_tool);
  if (!fit) return fit;
  const size_t n = world_from_tool.size();
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Matrix3d r = world_from_tool[i].linear();
      const Eigen::Vector3d rq = r * fit->tip_in_tool;
      Eigen::Matrix<double, 3, 6> j;
      j.leftCols<3>() << 0, rq.z(), -rq.y(), -rq.z(), 0, rq.x(), rq.y(), -rq.x(), 0;  // -[R q]x
      j.rightCols<3>() = Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d c = j * covariances[i] * j.transpose();
      Eigen::LLT<Eigen::Matrix3d> llt(c);
      const Eigen::Matrix3d w = llt.info() == Eigen::Success && c.allFinite() ? Eigen::Matrix3d(llt.solve(Eigen::Matrix3d::Identity()))
                                                                              : Eigen::Matrix3d::Identity();
      Eigen::Matrix<double, 3, 6> a;
      a.leftCols<3>() = r;
      a.rightCols<3>() = -Eigen::Matrix3d::Identity();
      normal += a.transpose() * w * a;
      rhs -= a.transpose() * w * world_from_tool[i].translation();
    }
    const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(normal);
    if (lu.rank() < 6) return fit;
    const Eigen::Matrix<double, 6, 1> x = lu.solve(rhs);
    fit->tip_in_tool = x.head<3>();
    fit->pivot_in_world = x.tail<3>();
  }
  double sum = 0;
  for (const auto& pose : world_from_tool) sum += (pose * fit->tip_in_tool - fit->pivot_in_world).squaredNorm();
  fit->rms_residual = std::sqrt(sum / static_cast<double>(n));
  return fit;
}

std::optional<TrimmedPivot> TrimmedPivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool, double outlier_sigmas,
                                                    int rounds) {
  if (!(outlier_sigmas > 0)) throw std::invalid_argument("pivot calibration: outlier_sigmas must be positive");
  TrimmedPivot out;
  std::vector<bool> used(world_from_tool.size(), true);
  std::vector<Eigen::Isometry3d> kept = world_from_tool;
  for (int round = 0;; ++round) {
    const std::optional<PosePivot> fit = PivotCalibration(kept);
    if (!fit) return round == 0 ? std::nullopt : std::optional<TrimmedPivot>(out);  // out: the last round that fitted
    out.fit = *fit;
    out.used = used;
    out.used_count = static_cast<int>(kept.size());
    if (round == rounds) break;
    std::vector<double> residual(world_from_tool.size()), kept_residual;
    for (size_t i = 0; i < world_from_tool.size(); ++i) {
      residual[i] = (world_from_tool[i] * fit->tip_in_tool - fit->pivot_in_world).norm();
      if (used[i]) kept_residual.push_back(residual[i]);
    }
    const auto middle = kept_residual.begin() + static_cast<std::ptrdiff_t>(kept_residual.size() / 2);
    std::nth_element(kept_residual.begin(), middle, kept_residual.end());
    const double limit = outlier_sigmas * *middle / 1.538;
    std::vector<bool> next_used(world_from_tool.size());
    std::vector<Eigen::Isometry3d> next;
    for (size_t i = 0; i < world_from_tool.size(); ++i) {
      next_used[i] = residual[i] <= limit;
      if (next_used[i]) next.push_back(world_from_tool[i]);
    }
    if (next_used == used || next.size() < 3) break;
    used = std::move(next_used);
    kept = std::move(next);
  }
  return out;
}

double RotationRangeDeg(const std::vector<Eigen::Isometry3d>& world_from_tool) {
  double widest = 0;
  if (world_from_tool.empty()) return widest;
  for (const auto& pose : world_from_tool)
    widest = std::max(widest, Eigen::AngleAxisd(world_from_tool.front().linear().transpose() * pose.linear()).angle());
  return widest * 180.0 / M_PI;
}

}  // namespace st::vision
