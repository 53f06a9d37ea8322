// Overlay of a forceps pose (and optionally its truth) on a frame, for looking at results: estimated jaws
// and shaft direction in green (left tip) / blue (right tip) / yellow (joint, shaft), truth as white
// crosses, the tip hypotheses as magenta rings, the region of interest in grey, and a line of text with opening and confidence.
// Thread-safety: a free function drawing into the caller's image.
#pragma once
#include <opencv2/core.hpp>

#include "vision/forceps/forceps_tracker.h"
#include "vision/forceps/forceps_truth.h"

namespace st::vision {

void DrawForcepsPose(cv::Mat& bgr, const ForcepsPose& pose, const ForcepsTruth* truth);

}  // namespace st::vision
