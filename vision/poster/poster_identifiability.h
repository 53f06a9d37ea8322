// Checks that any two crosses of a poster fix the camera pose without ambiguity.
//
// A camera that sees only crosses i and j measures their codes and, through their feature points, their
// relative placement: the position of j's centre and the direction of j's arm 0 in i's own frame (origin at
// i's centre, x along i's arm 0). That observation is ambiguous exactly when another ordered pair (k, l)
// has the same two codes and the same relative placement, because the pose from (k, l) would then explain
// the image equally well. This module lists such pairs of pairs, with a placement tolerance, so that a
// test can require none, and reports the codes' own margin (the smallest cyclic Hamming distance).
//
// Thread-safety: free functions on values.
#pragma once
#include <vector>

#include "vision/poster/poster_map.h"

namespace st::vision {

struct IdentifiabilityOptions {
  // Two relative placements closer than this (centre offset, mm) count as the same geometry. A pose solved
  // from the wrong pair would be off by at least this much, far beyond any detector error.
  double position_tolerance_mm = 20.0;
  // And arm-0 directions closer than this, radians.
  double angle_tolerance_rad = 0.1745;  // 10 degrees
  // Whether codes that differ in one arm count as "the same code" (a single misread arm).
  bool count_one_arm_misreads = true;
};

struct ConfusablePair {
  int i = -1, j = -1;  // the first ordered pair
  int k = -1, l = -1;  // the pair it could be mistaken for
  double offset_difference_mm = 0.0;
};

std::vector<ConfusablePair> FindConfusablePairs(const PosterMap& map, const IdentifiabilityOptions& options = {});

}  // namespace st::vision
