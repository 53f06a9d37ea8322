// The trocar issue's standard conditions, shared by tests, benchmarks and evaluations so that all of them
// measure the same thing: 640x480, 70 degrees across, k1 = -0.22, k2 = 0.06; the camera 1100-1700 mm
// below the poster, within 300 mm of its centre, tilted up to 20 degrees about both axes, any yaw; noise
// sigma 3, blur sigma 0.7 px, gain 0.6-1.2, JPEG quality 85, two occluders of 30-160 px.
// Thread-safety: pure functions of their arguments (the random generator is the caller's).
#pragma once
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "vision/render/trocar_renderer.h"

namespace st::vision {

// One camera pose drawn uniformly from the standard ranges.
Eigen::Isometry3d RandomStandardPose(std::mt19937& rng);

// A smooth camera path of `frames` poses at 30 Hz that stays inside the standard ranges: the trocar
// pivoting and drifting at a few degrees and centimetres per second, as a task moves it.
std::vector<Eigen::Isometry3d> StandardTrajectory(std::mt19937& rng, int frames);

ImagingOptions StandardImaging(std::mt19937& rng);

// A frame spec at a pose with standard imaging and two random occluders.
TrocarFrameSpec StandardFrameSpec(const Eigen::Isometry3d& room_from_camera, std::mt19937& rng);

// Covers everything but the given image regions with occluder-like clutter (dark, textured), in place:
// the "80 % of the view obstructed" condition, where only a few crosses remain visible.
void ObstructAllBut(cv::Mat& bgr, const std::vector<std::vector<cv::Point>>& visible_regions, std::mt19937& rng);

}  // namespace st::vision
