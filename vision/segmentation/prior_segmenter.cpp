#include "vision/segmentation/prior_segmenter.h"

#include <stdexcept>

namespace st::vision {

std::string PriorSegmenterOptions::Check() const {
  if (auto e = shape.Check(); !e.empty()) return "shape: " + e;
  if (auto e = colour.Check(); !e.empty()) return "colour: " + e;
  if (auto e = alignment.Check(); !e.empty()) return "alignment: " + e;
  if (auto e = mask.Check(); !e.empty()) return "mask: " + e;
  return "";
}

PriorSegmenter::PriorSegmenter(const PinholeCamera& camera, PriorSegmenterOptions options) : camera_(camera), options_(std::move(options)) {
  if (auto e = camera.Check(); !e.empty()) throw std::invalid_argument("prior segmenter camera: " + e);
  if (auto e = options_.Check(); !e.empty()) throw std::invalid_argument("prior segmenter options: " + e);
}

PriorSegmentation PriorSegmenter::Segment(const cv::Mat& bgr, const InstrumentPrior& prior) const {
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != camera_.width || bgr.rows != camera_.height)
    throw std::invalid_argument("prior segmenter: the frame must be 8-bit BGR of the camera's size");
  PriorSegmentation out;
  out.prior = ProjectShapePrior(camera_, prior, options_.shape);
  out.tissue = EstimateTissueColour(bgr, out.prior, options_.colour);
  out.likelihood = ToolLikelihood(bgr, out.tissue, options_.colour);
  std::optional<Eigen::Vector2d> tip_px;
  if (prior.tip_in_camera.z() > options_.shape.near_mm) tip_px = camera_.project(prior.tip_in_camera);
  out.alignment = AlignPrior(out.prior, out.likelihood, options_.alignment, tip_px);
  out.aligned_prior = WarpPrior(out.prior, out.alignment);
  out.mask = ColourMask(out.aligned_prior, out.likelihood, options_.mask);
  return out;
}

}  // namespace st::vision
