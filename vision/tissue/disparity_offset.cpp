#include "vision/tissue/disparity_offset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::vision {
namespace {

double MedianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<DisparityCalibrationPoint> SampleCalibrationPoints(const cv::Mat& disparity_px, const cv::Mat& depth_mm, const cv::Rect& region,
                                                               int grid, int patch_px) {
  if (disparity_px.type() != CV_32F || depth_mm.type() != CV_32F || disparity_px.size() != depth_mm.size())
    throw std::invalid_argument("calibration points: CV_32F disparity and depth of one size expected");
  if (grid < 1 || patch_px < 3) throw std::invalid_argument("calibration points: grid >= 1 and patch_px >= 3 expected");
  const cv::Rect r = region & cv::Rect(0, 0, disparity_px.cols, disparity_px.rows);
  std::vector<DisparityCalibrationPoint> points;
  for (int gy = 0; gy < grid; ++gy)
    for (int gx = 0; gx < grid; ++gx) {
      const int cx = r.x + (2 * gx + 1) * r.width / (2 * grid), cy = r.y + (2 * gy + 1) * r.height / (2 * grid);
      const cv::Rect patch = cv::Rect(cx - patch_px / 2, cy - patch_px / 2, patch_px, patch_px) & r;
      std::vector<double> d, z;
      for (int v = patch.y; v < patch.y + patch.height; ++v)
        for (int u = patch.x; u < patch.x + patch.width; ++u) {
          const float dv = disparity_px.at<float>(v, u), zv = depth_mm.at<float>(v, u);
          if (std::isfinite(dv) && zv > 0) {
            d.push_back(dv);
            z.push_back(zv);
          }
        }
      if (d.empty() || 2 * static_cast<int>(d.size()) < patch.area()) continue;
      points.push_back({MedianOf(d), MedianOf(z)});
    }
  return points;
}

DisparityOffsetFit FitDisparityOffset(const std::vector<DisparityCalibrationPoint>& points, double focal_px, double baseline_mm) {
  if (!(focal_px > 0) || !(baseline_mm > 0)) throw std::invalid_argument("disparity offset: focal_px and baseline_mm must be > 0");
  if (points.size() < 3) throw std::invalid_argument("disparity offset: at least 3 calibration points needed, got " + std::to_string(points.size()));
  std::vector<double> residual;
  for (const auto& p : points) {
    if (!(p.depth_mm > 0) || !std::isfinite(p.measured_disparity_px)) throw std::invalid_argument("disparity offset: a calibration point has a non-positive depth or a non-finite disparity");
    residual.push_back(focal_px * baseline_mm / p.depth_mm - p.measured_disparity_px);
  }
  DisparityOffsetFit fit;
  fit.points = static_cast<int>(points.size());
  fit.offset_px = MedianOf(residual);
  for (auto& r : residual) r = std::abs(r - fit.offset_px);
  fit.spread_px = 1.4826 * MedianOf(residual);
  return fit;
}

}  // namespace st::vision
