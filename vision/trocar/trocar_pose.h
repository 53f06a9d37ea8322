// The per-frame answer of every ceiling target (poster crosses, ArUco boards, natural features): where
// the trocar camera is in the room and how much to trust it.
// Thread-safety: a plain value.
#pragma once
#include <Eigen/Geometry>
#include <optional>

namespace st::vision {

enum class PoseStatus {
  kOk,         // one solution, well determined
  kAmbiguous,  // the flat-target ambiguity could not be settled: `alternative` fits nearly as well
  kLost,       // no pose in this frame
};

const char* ToString(PoseStatus status);

struct TrocarPose {
  PoseStatus status = PoseStatus::kLost;
  // Camera frame (OpenCV: x right, y down, z forward) into the room frame (poster: z down into the room).
  Eigen::Isometry3d room_from_camera = Eigen::Isometry3d::Identity();
  // Covariance of [rotation; camera centre in room (mm)], the rotation as a small rotation vector (rad) in
  // the room frame: room_from_camera's rotation = Exp(delta) * estimate. With a motion prior it includes
  // the prior's information (the covariance of the filtered pose).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double rms_px = 0.0;  // RMS reprojection error of the inlier points
  int points = 0;       // feature points used
  int inliers = 0;      // points within the robust loss's core
  std::optional<Eigen::Isometry3d> alternative;  // the other flat-target solution, when it was close
  // A pose was found: one well determined, or one of two that fit nearly as well.
  bool valid() const { return status != PoseStatus::kLost; }
  // One well-determined pose: what a consumer may take as a measurement. An unsettled ambiguity (one
  // small cross without a prior, say) can be tens of degrees off, so it must not reach the room.
  bool settled() const { return status == PoseStatus::kOk; }
};

}  // namespace st::vision
