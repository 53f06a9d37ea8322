// What every ceiling target kind (poster crosses, ArUco boards) offers the trocar tracker: its feature
// points found in an image, as correspondences to room points on the ceiling plane.
// Thread-safety: implementations are immutable after construction; Detect is const and may be called
// from several ingest workers at once.
#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "vision/camera/camera_model.h"
#include "vision/trocar/planar_pose.h"

namespace st::vision {

class CeilingTarget {
 public:
  virtual ~CeilingTarget() = default;
  // Finds the target's points in a distorted image of `camera`. With a predicted pose the target may
  // search only where its features should appear (tracking mode); without, it searches the whole image.
  virtual std::vector<PlanarCorrespondence> Detect(const cv::Mat& image, const PinholeCamera& camera,
                                                   const Eigen::Isometry3d* predicted_room_from_camera) const = 0;
  // Points a pose needs before it is trusted: fewer than this is treated as no detection.
  virtual int min_points() const { return 8; }
};

}  // namespace st::vision
