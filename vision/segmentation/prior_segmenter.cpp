#include "vision/segmentation/prior_segmenter.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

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
  // The alignment works at reduced size: Q there from the reduced frame (area-averaged colours), a
  // quarter of the full map's cost at half size.
  const double k = options_.alignment.work_scale;
  cv::Mat small = bgr;
  if (k < 1) cv::resize(bgr, small, cv::Size(static_cast<int>(std::lround(bgr.cols * k)), static_cast<int>(std::lround(bgr.rows * k))), 0, 0, cv::INTER_AREA);
  const cv::Mat q_small = ToolLikelihood(small, out.tissue, options_.colour);
  std::optional<Eigen::Vector2d> tip_px;
  if (prior.tip_in_camera.z() > options_.shape.near_mm) tip_px = camera_.project(prior.tip_in_camera);
  out.alignment = AlignPrior(out.prior, q_small, options_.alignment, tip_px);
  out.aligned_prior = WarpPrior(out.prior, out.alignment);
  // Full-size Q only where the colour mask can look: around the aligned prior.
  out.likelihood = cv::Mat::zeros(bgr.size(), CV_32F);
  const cv::Rect bounds(0, 0, bgr.cols, bgr.rows);
  const int margin = options_.mask.dilate_px + static_cast<int>(std::ceil(3 * options_.mask.blur_sigma_px)) + 2;
  const cv::Rect box = cv::boundingRect(out.aligned_prior);
  const cv::Rect roi = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) & bounds;
  if (roi.area() > 0) ToolLikelihood(bgr(roi), out.tissue, options_.colour).copyTo(out.likelihood(roi));
  out.mask = ColourMask(out.aligned_prior, out.likelihood, options_.mask);
  return out;
}

}  // namespace st::vision
