// Diagnosis of the part detector's tip evidence against the truth, per frame: how far the nearest tip
// hypothesis lies from each true jaw tip (the CRF can only pick a hypothesis, so a tip without one within
// the tolerance cannot be found) and the forest's tip probability at the true tip (the largest over the
// grid points within one grid step, as the hypotheses are grid maxima). Summed over frames, split by the
// true jaw's image length: a jaw shorter than short_jaw_px points towards or away from the camera, where
// the patch holds more of the other jaw and the joint than of the tip.
// Thread-safety: free functions and plain values; safe from any thread.
#pragma once
#include <Eigen/Core>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/forceps/forceps_truth.h"
#include "vision/forceps/part_forest.h"

namespace st::vision {

struct TipEvidence {
  double nearest_hypothesis_px[2] = {1e9, 1e9};  // left, right true tip
  double tip_probability[2] = {0, 0};
  double jaw_px[2] = {0, 0};
};

// grey: the frame's 8-bit grey image; hypotheses: the tip hypotheses the tracker considered.
TipEvidence MeasureTipEvidence(const cv::Mat& grey, const ForcepsTruth& truth, const PartForest& forest,
                               const std::vector<Eigen::Vector2d>& hypotheses);

struct TipEvidenceFigures {
  double short_jaw_px = 40.0;
  struct Group {
    int tips = 0, within_10px = 0, within_5px = 0;
    std::vector<double> probability;
  };
  Group short_jaws, long_jaws;
  void Add(const TipEvidence& e);
  void Add(const TipEvidenceFigures& other);
};

}  // namespace st::vision
