#include "vision/segmentation/colour_mask.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

cv::Mat Disc(int radius) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)); }

}  // namespace

std::string ColourMaskOptions::Check() const {
  if (dilate_px < 0 || dilate_px > 50) return "dilate_px must be in [0, 50]";
  if (!(blur_sigma_px >= 0 && blur_sigma_px < 20)) return "blur_sigma_px must be in [0, 20)";
  if (!(threshold > 0 && threshold < 1)) return "threshold must be in (0, 1)";
  if (close_px < 0 || close_px > 20 || open_px < 0 || open_px > 20) return "close_px and open_px must be in [0, 20]";
  return "";
}

cv::Mat ColourMask(const cv::Mat& aligned_prior, const cv::Mat& likelihood, const ColourMaskOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("colour mask options: " + e);
  if (aligned_prior.empty() || aligned_prior.type() != CV_8U) throw std::invalid_argument("colour mask: the prior must be CV_8U");
  if (likelihood.type() != CV_32F || likelihood.size() != aligned_prior.size()) throw std::invalid_argument("colour mask: the likelihood must be CV_32F of the prior's size");
  cv::Mat region;
  if (o.dilate_px > 0) cv::dilate(aligned_prior, region, Disc(o.dilate_px));
  else region = aligned_prior.clone();
  region.convertTo(region, CV_32F, 1.0 / 255.0);
  if (o.blur_sigma_px > 0) cv::GaussianBlur(region, region, cv::Size(0, 0), o.blur_sigma_px);
  cv::Mat weighted = region.mul(likelihood);
  cv::Mat mask;
  cv::threshold(weighted, mask, o.threshold, 255, cv::THRESH_BINARY);
  mask.convertTo(mask, CV_8U);
  if (o.close_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, Disc(o.close_px));
  if (o.open_px > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, Disc(o.open_px));
  return mask;
}

double Dice(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_8U || b.type() != CV_8U) throw std::invalid_argument("dice: two CV_8U masks of one size expected");
  const int na = cv::countNonZero(a), nb = cv::countNonZero(b);
  if (na + nb == 0) return 1.0;
  cv::Mat both;
  cv::bitwise_and(a != 0, b != 0, both);
  return 2.0 * cv::countNonZero(both) / (na + nb);
}

}  // namespace st::vision
