// Pivot fits: the point of a set of 3D lines that pass (nearly) through one point, and the classic pivot
// calibration from rigid poses of a tool rotated about a fixed tip.
//
// Lines (p_i, unit d_i): minimise sum_i |(I - d_i d_i^T)(x - p_i)|^2, the squared distances of x to the
// lines; the normal equations are  (sum_i P_i) x = sum_i P_i p_i  with the projector P_i = I - d_i d_i^T.
// The system is singular when every line is parallel (no insertion point); its smallest eigenvalue over
// the line count measures the angular spread, and the fit is refused below min_spread.
//
// Poses (world_from_tool_i = [R_i | t_i]) of a tool pivoting about a fixed point: the tip offset
// q_in_tool and the pivot p_in_world satisfy  R_i q + t_i = p  for every i, stacked as the linear
// least-squares system [R_i  -I] [q; p] = -t_i (3n x 6), solved by a rank-revealing QR.
//
// With each pose's covariance Sigma_i (6 x 6 over [room-frame rotation vector; position], the trackers'
// convention), the residual r_i = R_i q + t_i - p has covariance C_i = J_i Sigma_i J_i^T with
// J_i = [-[R_i q]x  I]: a pose tracked from a distant ceiling is uncertain mostly along its tilt-shift
// ambiguity, and weighting by C_i^-1 discounts that direction. Generalised least squares,
//   sum_i A_i^T C_i^-1 A_i [q; p] = -sum_i A_i^T C_i^-1 t_i,  A_i = [R_i  -I],
// iterated (C_i depends on q) from the unweighted answer.
//
// Recorded sequences hold the odd wrong pose (a misread cross, a hand over the lens). The trimmed fit
// drops poses whose residual is beyond outlier_sigmas of the residuals' robust scale and refits: for
// Gaussian residuals of sigma per axis the residual norm has median 1.538 sigma, so sigma is estimated
// as median / 1.538 without the outliers' pull.
//
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace st::vision {

struct Line3d {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();  // need not be unit; normalised inside
};

struct LinePivot {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double rms_distance = 0;  // RMS distance of the point to the lines, in the lines' unit
  double spread = 0;        // smallest eigenvalue of (1/n) sum P_i: 0 for parallel lines, up to 2/3
};

// nullopt for fewer than two lines or a spread under min_spread (1e-4: lines within ~0.6 degrees of
// each other). Throws std::invalid_argument for a zero direction.
std::optional<LinePivot> PointClosestToLines(const std::vector<Line3d>& lines, double min_spread = 1e-4);

struct PosePivot {
  Eigen::Vector3d tip_in_tool = Eigen::Vector3d::Zero();
  Eigen::Vector3d pivot_in_world = Eigen::Vector3d::Zero();
  double rms_residual = 0;  // RMS of |R_i q + t_i - p|
};

// nullopt for fewer than three poses or rotations too similar to separate q from p (rank < 6).
std::optional<PosePivot> PivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool);
// The same weighted by each pose's covariance (one per pose, else std::invalid_argument); a covariance
// that is not positive definite falls back to identity weight for its pose.
std::optional<PosePivot> PivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool,
                                          const std::vector<Eigen::Matrix<double, 6, 6>>& covariances);

struct TrimmedPivot {
  PosePivot fit;
  std::vector<bool> used;  // per input pose: kept by the last round
  int used_count = 0;
};

// Unweighted fit, then up to `rounds` rounds dropping poses with |R_i q + t_i - p| > outlier_sigmas
// sigma and refitting. nullopt as PivotCalibration. Throws std::invalid_argument for outlier_sigmas <= 0.
std::optional<TrimmedPivot> TrimmedPivotCalibration(const std::vector<Eigen::Isometry3d>& world_from_tool,
                                                    double outlier_sigmas = 4.0, int rounds = 3);

// The largest angle, degrees, between any pose's rotation and the first's: how far the sequence pivots.
double RotationRangeDeg(const std::vector<Eigen::Isometry3d>& world_from_tool);

}  // namespace st::vision
