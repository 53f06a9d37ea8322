#include "vision/forceps/bezier_connectivity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string ConnectivityOptions::Check() const {
  if (!(edge_threshold > 0)) return "edge_threshold must be positive";
  if (control_offsets.empty() || half_widths.empty()) return "control_offsets and half_widths must not be empty";
  for (double h : half_widths)
    if (!(h > 0 && h < 0.5)) return "half_widths must be in (0, 0.5)";
  if (!(t_begin >= 0 && t_begin < t_end && t_end <= 1)) return "need 0 <= t_begin < t_end <= 1";
  if (!(epsilon > 0 && epsilon < 1)) return "epsilon must be in (0, 1)";
  return "";
}

EdgeMap::EdgeMap(const cv::Mat& grey, const cv::Rect& region, const ConnectivityOptions& options) : options_(options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("connectivity: " + e);
  if (grey.empty() || grey.type() != CV_8U) throw std::invalid_argument("connectivity: the image must be non-empty 8-bit grey");
  region_ = region & cv::Rect(0, 0, grey.cols, grey.rows);
  if (region_.empty()) throw std::invalid_argument("connectivity: the region does not overlap the image");
  cv::Mat gx, gy, mag;
  cv::Sobel(grey(region_), gx, CV_32F, 1, 0, 3, 1.0 / 8.0);  // scaled to levels per px
  cv::Sobel(grey(region_), gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  cv::Mat thresholded = mag > options.edge_threshold;
  cv::dilate(thresholded, edges_, cv::Mat::ones(3, 3, CV_8U));
}

double EdgeMap::Side(const Eigen::Vector2d& c, const Eigen::Vector2d& p, const Eigen::Vector2d& t, double offset_px) const {
  const double length = (t - c).norm() + 2.0 * (p - 0.5 * (c + t)).norm();
  const int k = std::max(2, static_cast<int>(length * (options_.t_end - options_.t_begin)));
  double score = 0;
  int run = 0;
  for (int s = 0; s < k; ++s) {
    const double u = options_.t_begin + (options_.t_end - options_.t_begin) * (s + 0.5) / k, v = 1 - u;
    const Eigen::Vector2d b = v * v * c + 2 * u * v * p + u * u * t;
    Eigen::Vector2d tangent = 2 * v * (p - c) + 2 * u * (t - p);
    const double tn = tangent.norm();
    if (tn < 1e-9) continue;
    const Eigen::Vector2d q = b + offset_px * Eigen::Vector2d(-tangent.y(), tangent.x()) / tn;
    if (edge(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())))) {
      ++run;
    } else {
      score += static_cast<double>(run) * run;
      run = 0;
    }
  }
  score += static_cast<double>(run) * run;
  return score / (static_cast<double>(k) * k);
}

double EdgeMap::Connectivity(const Eigen::Vector2d& joint_px, const Eigen::Vector2d& tip_px) const {
  const Eigen::Vector2d ct = tip_px - joint_px;
  const double len = ct.norm();
  if (len < 4) return options_.epsilon;
  const Eigen::Vector2d n(-ct.y() / len, ct.x() / len);
  double best = 0;
  for (double dp : options_.control_offsets) {
    const Eigen::Vector2d p = 0.5 * (joint_px + tip_px) + dp * len * n;
    for (double h : options_.half_widths) {
      const double half = std::max(2.0, h * len);
      best = std::max(best, 0.5 * (Side(joint_px, p, tip_px, half) + Side(joint_px, p, tip_px, -half)));
    }
  }
  return std::max(best, options_.epsilon);
}

}  // namespace st::vision
