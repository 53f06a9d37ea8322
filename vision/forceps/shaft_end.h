// Where the shaft's silhouette ends towards the jaws, in the image: from the measured edge station nearest
// the joint, profiles across the shaft (ShaftProfileEdges) are taken 1 px apart towards the joint for as
// long as both their edges lie on the image lines of the shaft's measured edges; the end is the last
// profile that does, before `misses` in a row that do not (a clevis or the jaws are narrower than the
// shaft, so their edges leave the lines; tissue beyond has none). With the instrument's geometry this
// places the jaws' pivot a clevis length ahead of the end, which the forest's joint cannot: where a shaft
// ends over a clevis looks like the toy grasper's joint (the shaft ending where steel begins).
// Thread-safety: a free function on values; safe from any thread.
#pragma once
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision/forceps/shaft_axis.h"

namespace st::vision {

struct ShaftEndOptions {
  // A profile's edge within this of its side's line is still the shaft's, px: the stations' inliers lie
  // within max_edge_residual_px (1.5) of the lines, and a clevis leaving the shaft at 0.85 of its radius is
  // 3 px narrower per side on a 20 px radius.
  double edge_tolerance_px = 1.5;
  // Profiles in a row off the lines that end the shaft: one may miss on a specular stripe or a vessel.
  int misses = 2;
  // Whether the end is taken as rounded, a hemisphere of the shaft's radius (the renderer's; real shafts
  // are rounded or chamfered where they meet the clevis): its silhouette leaves the lines only part-way
  // over the cap, so the end found is moved back by that part (without: 5-7 px ahead of the renders' true
  // end at radii of 12-22 px, tests/vision/forceps_shaft_end_test.cpp).
  bool rounded_end = true;
  // Longest walk, px: far past any joint in a 640x480 frame.
  int max_steps = 800;
  std::string Check() const;
};

// parts give the direction (joint -> shaft) that FindShaftEdges measured `edges` along; half_px and min_step
// are its profile's (ShaftAxisOptions::max_half_width_px, min_step). nullopt when the edges have fewer
// than two points a side or the first profile is already off the lines. Throws std::invalid_argument for an
// image that is not 8-bit BGR or grey or options that fail Check().
std::optional<Eigen::Vector2d> FindShaftEndPx(const cv::Mat& image, const ShaftEdges& edges, const PartPoints& parts, int half_px, double min_step,
                                              const ShaftEndOptions& options = {});

}  // namespace st::vision
