// Camera pose from points of a flat ceiling target (z = 0 in the room), both solutions of the
// flat-target ambiguity exposed, refined over all points with a robust loss and a soft motion prior.
// Thread-safety: free function on values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vision/camera/camera_model.h"
#include "vision/trocar/trocar_pose.h"

namespace st::vision {

struct PlanarCorrespondence {
  Eigen::Vector3d p_in_room;    // on the target, mm; z must be 0
  Eigen::Vector2d observed_px;  // distorted pixel where the camera saw it
  // Points of one printed feature (a cross, a marker) share a group: the robust loss weighs a group as
  // a whole, since what goes wrong (a misread code, an occluder) goes wrong for the whole feature. -1 puts
  // the point in a group of its own.
  int group = -1;
  // How the observed point moves, pixels, when each of the two edges that make it is seen one pixel
  // further out, and which of the kDilationClasses dilations each edge takes; zero for a point without
  // edges (an ArUco corner). A printed silhouette is seen dilated by ink spread and by the blur of its thin
  // dark outline against the colour inside, so by an amount that depends on that colour; the corners of a
  // cross move by this apart, and convex and concave corners move in opposite directions, which a pose
  // cannot mimic, so the solve estimates the dilations shared by every edge of a class instead of taking
  // them for perspective.
  std::array<Eigen::Vector2d, 2> dilation_px = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<int, 2> dilation_class = {0, 0};
};

// Dilation classes of PlanarCorrespondence: the cross poster uses one per palette colour.
constexpr int kDilationClasses = 6;

// Where the previous frames say the camera should be now, and how far it may plausibly have moved.
// A soft prior: a frame that disagrees strongly (a bump, a loss and re-acquisition) follows the data.
struct MotionPrior {
  Eigen::Isometry3d predicted_room_from_camera = Eigen::Isometry3d::Identity();
  // 1-sigma motion per frame. The published Smart-Trocar bound is 5 mm and 4 degrees per frame at 30 Hz.
  double rotation_sigma_rad = 4.0 * 3.14159265358979 / 180.0;
  double position_sigma_mm = 5.0;
  // When set, replaces the two sigmas: the inverse covariance of the prediction in the coordinates of
  // TrocarPose::covariance (a filter's predicted covariance, anisotropic and correlated). The prior is
  // then the Mahalanobis distance under a Huber loss of scale sqrt(gate_chi2): quadratic for a prediction
  // the data agree with, fading linearly for one they contradict.
  std::optional<Eigen::Matrix<double, 6, 6>> information;
  double gate_chi2 = 22.5;  // chi-square, 6 degrees of freedom, 99.9 %
};

struct PlanarPoseOptions {
  // Huber loss scale, pixels: residuals beyond it count linearly, so one wrong point cannot drag the pose.
  // Sub-pixel corners under standard noise sit well inside 1 px.
  double huber_px = 1.0;
  // 1-sigma image noise of a point, pixels, per axis: how the reprojection term (in pixels) is weighed
  // against a prior given as an information matrix. Cross corners under the standard conditions scatter
  // 0.15-0.2 px RMS per axis about the truth (rendered frames against ground truth).
  double point_sigma_px = 0.2;
  // The second flat-target solution is reported as an alternative, and the pose as ambiguous, when its
  // cost is within this factor of the best one and no prior tells them apart.
  double ambiguity_cost_ratio = 2.0;
  // Points whose final residual is above this are not inliers (they still enter the robust fit).
  double inlier_px = 3.0;
  int max_iterations = 25;
  // 1-sigma prior on each silhouette dilation (PlanarCorrespondence::dilation_px), pixels: blur
  // against a ~1.5 px outline shifts an edge by a few hundredths of a pixel, ink spread by up to a few
  // tenths. 0 turns the estimate off.
  double dilation_sigma_px = 0.5;
  // With a motion prior the solve starts from the predicted pose; the two flat-target solutions (IPPE)
  // are tried as well only when there are fewer points than this, where a flip is plausible.
  int ambiguity_check_below_points = 40;
  std::string Check() const;
};

// Needs at least 4 points, not all on one line. Returns status kLost when the points cannot give a pose
// (degenerate layout, solver failure), never throws for ordinary data; throws std::invalid_argument for
// broken contracts (bad options, points off the z = 0 plane).
TrocarPose EstimatePlanarPose(const std::vector<PlanarCorrespondence>& points, const PinholeCamera& camera,
                              const PlanarPoseOptions& options = {},
                              const std::optional<MotionPrior>& prior = std::nullopt);

}  // namespace st::vision
