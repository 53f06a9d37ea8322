// Instrument segmentation with a kinematic prior (after the thesis "Vision Based Surgical Tool Tracking
// with Robot Kinematics Prior"), the prior here coming from the Smart-Trocar's tracked ports: the
// instrument's projected shape U (shape_prior.h), the colour likelihood Q with the tissue's colour
// estimated outside U (colour_likelihood.h), U aligned with Q by phase correlation (prior_alignment.h),
// and the colour mask inside the aligned prior (colour_mask.h).
//
// Thread-safety: a PriorSegmenter is immutable after construction; Segment() is const and may be called
// from several threads at once.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "vision/camera/camera_model.h"
#include "vision/segmentation/colour_likelihood.h"
#include "vision/segmentation/colour_mask.h"
#include "vision/segmentation/prior_alignment.h"
#include "vision/segmentation/shape_prior.h"

namespace st::vision {

struct PriorSegmenterOptions {
  ShapePriorOptions shape;
  ColourLikelihoodOptions colour;
  PriorAlignmentOptions alignment;
  ColourMaskOptions mask;
  std::string Check() const;
};

struct PriorSegmentation {
  cv::Mat prior;          // U as projected, CV_8U
  cv::Mat aligned_prior;  // U after the alignment, CV_8U
  cv::Mat likelihood;     // Q, CV_32F of the frame's size, computed around the aligned prior (0 elsewhere)
  cv::Mat mask;           // the instrument, CV_8U 0/255
  PriorAlignment alignment;
  TissueColourModel tissue;
};

class PriorSegmenter {
 public:
  // Throws std::invalid_argument for a bad camera or options.
  PriorSegmenter(const PinholeCamera& camera, PriorSegmenterOptions options);
  // bgr: 8-bit BGR of the camera's size. Throws std::invalid_argument otherwise or for a bad prior.
  PriorSegmentation Segment(const cv::Mat& bgr, const InstrumentPrior& prior) const;
  const PinholeCamera& camera() const { return camera_; }

 private:
  PinholeCamera camera_;
  PriorSegmenterOptions options_;
};

}  // namespace st::vision
