#include "vision/tissue/rectification_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace st::vision {
namespace {

cv::Mat Grey(const cv::Mat& m) {
  if (m.type() == CV_8U) return m;
  cv::Mat g;
  cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
  return g;
}

double MedianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::string RectificationCheckOptions::Check() const {
  if (max_features < 10) return "max_features must be >= 10";
  if (!(feature_quality > 0 && feature_quality < 1)) return "feature_quality must be in (0, 1)";
  if (min_distance_px < 1 || window_px < 5) return "min_distance_px must be >= 1 and window_px >= 5";
  if (min_matches < 5) return "min_matches must be >= 5";
  if (!(tolerance_px > 0) || !(outlier_px > 0)) return "tolerance_px and outlier_px must be > 0";
  return "";
}

RectificationCheck CheckRectification(const cv::Mat& left, const cv::Mat& right, const RectificationCheckOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("rectification check options: " + e);
  if (left.empty() || left.size() != right.size() || left.type() != right.type() || (left.type() != CV_8U && left.type() != CV_8UC3))
    throw std::invalid_argument("rectification check: two 8-bit grey or BGR images of one size expected");
  const cv::Mat gl = Grey(left), gr = Grey(right);
  std::vector<cv::Point2f> pl, pr;
  cv::goodFeaturesToTrack(gl, pl, o.max_features, o.feature_quality, o.min_distance_px);
  RectificationCheck out;
  if (static_cast<int>(pl.size()) < o.min_matches) return out;
  std::vector<uchar> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(gl, gr, pl, pr, status, err, cv::Size(o.window_px, o.window_px), 3);
  std::vector<double> dy;
  for (size_t i = 0; i < pl.size(); ++i)
    if (status[i] && pr[i].x >= 0 && pr[i].y >= 0 && pr[i].x < gl.cols && pr[i].y < gl.rows) dy.push_back(pr[i].y - pl[i].y);
  if (static_cast<int>(dy.size()) < o.min_matches) return out;
  const double m0 = MedianOf(dy);
  std::vector<double> inliers;
  for (double d : dy)
    if (std::abs(d - m0) <= o.outlier_px) inliers.push_back(d);
  if (static_cast<int>(inliers.size()) < o.min_matches) return out;
  out.measured = true;
  out.matches = static_cast<int>(inliers.size());
  out.vertical_offset_px = MedianOf(inliers);
  std::vector<double> dev;
  for (double d : inliers) dev.push_back(std::abs(d - out.vertical_offset_px));
  out.spread_px = 1.4826 * MedianOf(dev);
  out.rectified = std::abs(out.vertical_offset_px) <= o.tolerance_px;
  return out;
}

cv::Mat ShiftRows(const cv::Mat& image, double offset_px) {
  if (image.empty()) throw std::invalid_argument("shift rows: empty image");
  if (!std::isfinite(offset_px)) throw std::invalid_argument("shift rows: the offset must be finite");
  const cv::Matx23d m(1, 0, 0, 0, 1, -offset_px);
  cv::Mat out;
  cv::warpAffine(image, out, cv::Mat(m), image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace st::vision
