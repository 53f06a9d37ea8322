#include "vision/tissue/tip_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace st::vision {

std::string TipSphereOptions::Check() const {
  if (!(radius_mm > 0.5 && radius_mm < 200)) return "radius_mm must be in (0.5, 200)";
  if (instrument_margin_px < 0 || instrument_margin_px > 50) return "instrument_margin_px must be in [0, 50]";
  return "";
}

std::optional<TipDepthMap> TipSphereRegion(const PinholeCamera& left, const Eigen::Vector3d& tip_in_camera, const TipSphereOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("tip sphere options: " + e);
  if (!tip_in_camera.allFinite()) throw std::invalid_argument("tip sphere: the tip must be finite");
  if (tip_in_camera.z() <= options.radius_mm) return std::nullopt;
  TipDepthMap map;
  map.centre_px = left.project(tip_in_camera);
  // The sphere's silhouette seen from distance D subtends asin(R / D); its image radius at the tip's
  // pixel is ~ f tan(asin(R / D)) (exact on the optical axis).
  const double d = tip_in_camera.norm();
  map.radius_px = left.fx * std::tan(std::asin(std::min(1.0, options.radius_mm / d)));
  const int r = static_cast<int>(std::ceil(map.radius_px));
  const cv::Rect box(static_cast<int>(std::floor(map.centre_px.x())) - r, static_cast<int>(std::floor(map.centre_px.y())) - r, 2 * r + 2, 2 * r + 2);
  map.region = box & cv::Rect(0, 0, left.width, left.height);
  if (map.region.area() == 0) return std::nullopt;
  return map;
}

std::optional<TipDepthMap> TipSphereDepth(const cv::Mat& left, const cv::Mat& right, const cv::Mat& instrument_mask, const cv::Mat& right_instrument_mask,
                                          const PinholeCamera& camera, double baseline_mm, const Eigen::Vector3d& tip_in_camera,
                                          const StereoDisparity& disparity, const TipSphereOptions& options) {
  if (!(baseline_mm > 0)) throw std::invalid_argument("tip sphere depth: baseline_mm must be > 0");
  if (left.cols != camera.width || left.rows != camera.height) throw std::invalid_argument("tip sphere depth: the images must have the camera's size");
  if (!instrument_mask.empty() && (instrument_mask.size() != left.size() || instrument_mask.type() != CV_8U))
    throw std::invalid_argument("tip sphere depth: the instrument mask must be CV_8U of the image's size");
  if (!right_instrument_mask.empty() && (right_instrument_mask.size() != left.size() || right_instrument_mask.type() != CV_8U))
    throw std::invalid_argument("tip sphere depth: the right instrument mask must be CV_8U of the image's size");
  auto map = TipSphereRegion(camera, tip_in_camera, options);
  if (!map) return std::nullopt;
  const cv::Mat disp = disparity.Compute(left, right, map->region);
  cv::Mat excluded;
  if (!instrument_mask.empty()) {
    const int k = 2 * options.instrument_margin_px + 1;
    cv::dilate(instrument_mask(map->region), excluded, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  cv::Mat right_excluded;
  if (!right_instrument_mask.empty()) {
    const int k = 2 * options.instrument_margin_px + 1;
    cv::dilate(right_instrument_mask, right_excluded, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  map->depth_mm = cv::Mat(left.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const double fb = camera.fx * baseline_mm, r2 = map->radius_px * map->radius_px, radius2_mm = options.radius_mm * options.radius_mm;
  std::vector<double> depths;
  for (int v = map->region.y; v < map->region.y + map->region.height; ++v) {
    const float* d = disp.ptr<float>(v);
    float* z = map->depth_mm.ptr<float>(v);
    const uchar* ex = excluded.empty() ? nullptr : excluded.ptr<uchar>(v - map->region.y);
    for (int u = map->region.x; u < map->region.x + map->region.width; ++u) {
      const double du = u - map->centre_px.x(), dv = v - map->centre_px.y();
      if (du * du + dv * dv > r2 || !(d[u] > 0) || (ex && ex[u - map->region.x])) continue;
      if (!right_excluded.empty()) {
        const int partner = static_cast<int>(std::lround(u - d[u]));
        if (partner >= 0 && partner < left.cols && right_excluded.at<uchar>(v, partner)) continue;
      }
      // The point must lie in the sphere itself, not only in its image: a match gone wrong in a
      // half-occlusion beside the shaft lands far in front of or behind it.
      const double zz = fb / d[u];
      const Eigen::Vector3d p((u - camera.cx) * zz / camera.fx, (v - camera.cy) * zz / camera.fy, zz);
      if ((p - tip_in_camera).squaredNorm() > radius2_mm) continue;
      z[u] = static_cast<float>(zz);
      depths.push_back(zz);
    }
  }
  map->valid_pixels = static_cast<int>(depths.size());
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + static_cast<long>(depths.size() / 2), depths.end());
    map->median_depth_mm = depths[depths.size() / 2];
  }
  return map;
}

}  // namespace st::vision
