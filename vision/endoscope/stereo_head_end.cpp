#include "vision/endoscope/stereo_head_end.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace st::vision {
namespace {

Eigen::Vector3d Chroma(const cv::Vec3b& v) {
  const double grey = (v[0] + v[1] + v[2]) / 3.0;
  return Eigen::Vector3d(v[0] - grey, v[1] - grey, v[2] - grey);
}

bool Inside(const cv::Mat& image, const Eigen::Vector2d& p) {
  return p.x() >= 0 && p.y() >= 0 && p.x() <= image.cols - 1 && p.y() <= image.rows - 1;
}

cv::Vec3b At(const cv::Mat& image, const Eigen::Vector2d& p) {
  return image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
}

double MedianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::string HeadEndOptions::Check() const {
  if (!(max_head_widths > 0)) return "max_head_widths must be positive";
  if (!(band_widths > 0)) return "band_widths must be positive";
  if (!(min_coverage_widths > 0 && min_coverage_widths < 1)) return "min_coverage_widths must be in (0, 1)";
  if (!(jaw_radius_widths >= 0 && jaw_radius_widths < 1)) return "jaw_radius_widths must be in [0, 1)";
  if (!(min_chroma_contrast > 0)) return "min_chroma_contrast must be positive";
  if (!(clipped_level > 0 && clipped_level <= 255)) return "clipped_level must be in (0, 255]";
  return "";
}

double InstrumentCoverage::operator()(const cv::Vec3b& bgr) const {
  if (std::max({bgr[0], bgr[1], bgr[2]}) >= clipped_level) return 0.0;
  return 1.0 - std::clamp((Chroma(bgr) - instrument_chroma).dot(tissue_direction), 0.0, 1.0);
}

std::optional<HeadEnd> FindHeadEnd(const cv::Mat& bgr, const InstrumentTrack& shaft, const HeadEndOptions& o) {
  if (auto e = o.Check(); !e.empty()) throw std::invalid_argument("HeadEndOptions: " + e);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("FindHeadEnd needs an 8-bit BGR image");
  const Eigen::Vector2d tip = shaft.tip_px, ahead = -shaft.axis.dir, side(-ahead.y(), ahead.x());
  const double width = std::abs(shaft.borders[0].signed_distance(tip) - shaft.borders[1].signed_distance(tip));
  if (!(width >= 2.0)) return std::nullopt;

  // Colours: the shaft's interior behind its end, the tissue beside the band and beyond the longest head.
  std::vector<double> sc[3], tc[3];
  auto add = [&](const Eigen::Vector2d& p, std::vector<double>* into) {
    if (!Inside(bgr, p)) return;
    const Eigen::Vector3d c = Chroma(At(bgr, p));
    for (int k = 0; k < 3; ++k) into[k].push_back(c[k]);
  };
  const double head = o.max_head_widths * width, band = o.band_widths * width;
  for (int i = 0; i < 24; ++i) {
    const double u = (i + 0.5) / 24.0;
    for (double v : {-0.2, 0.0, 0.2}) add(tip + (0.5 + 2.0 * u) * width * -ahead + v * width * side, sc);
    for (double v : {-1.0, 1.0}) add(tip + u * head * ahead + v * (band + 0.5 * width) * side, tc);
    add(tip + (head + 0.5 * width) * ahead + (u - 0.5) * 2.0 * band * side, tc);
  }
  if (sc[0].size() < 8 || tc[0].size() < 8) return std::nullopt;
  HeadEnd out;
  out.coverage.clipped_level = o.clipped_level;
  Eigen::Vector3d tissue;
  for (int k = 0; k < 3; ++k) {
    out.coverage.instrument_chroma[k] = MedianOf(sc[k]);
    tissue[k] = MedianOf(tc[k]);
  }
  const Eigen::Vector3d contrast = tissue - out.coverage.instrument_chroma;
  if (contrast.norm() < o.min_chroma_contrast) return std::nullopt;
  out.coverage.tissue_direction = contrast / contrast.squaredNorm();

  // Coverage profile, one station per pixel; across at most 32 samples.
  const int lateral = std::clamp(static_cast<int>(std::ceil(2.0 * band)), 8, 32);
  const double lateral_step = 2.0 * band / lateral;
  std::vector<double> profile;
  for (double s = 0; s <= head; s += 1.0) {
    double c = 0;
    int n = 0;
    for (int j = 0; j < lateral; ++j) {
      const Eigen::Vector2d p = tip + s * ahead + (-band + (j + 0.5) * lateral_step) * side;
      if (!Inside(bgr, p)) continue;
      c += out.coverage(At(bgr, p));
      ++n;
    }
    if (n < lateral / 2) break;  // the band leaves the image: the head may go on, stop here
    profile.push_back(c * lateral_step * lateral / n);
  }
  if (profile.empty()) return std::nullopt;
  // The head's far end: the first two stations in a row under the least coverage.
  const double floor_px = o.min_coverage_widths * width;
  size_t end = profile.size();
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    if (profile[i] < floor_px && profile[i + 1] < floor_px) {
      end = i;
      break;
    }
  }
  const double r = o.jaw_radius_widths * width;
  if (end == 0 || static_cast<double>(end) < r) {  // no head: the shaft's own end
    out.tip_px = tip;
    out.end_station_px = 0;
    return out;
  }
  double plateau = 0;
  const size_t from = static_cast<size_t>(std::max(0.0, static_cast<double>(end) - 2.0 * r - 1.0));
  for (size_t i = from; i < end; ++i) plateau = std::max(plateau, profile[i]);
  // Last crossing of half the plateau before the end, interpolated between stations.
  double station = static_cast<double>(end);
  for (size_t i = end; i-- > from;) {
    if (profile[i] >= 0.5 * plateau) {
      const double next = i + 1 < profile.size() ? profile[i + 1] : 0.0;
      station = static_cast<double>(i) + (profile[i] - 0.5 * plateau) / std::max(1e-9, profile[i] - next);
      break;
    }
  }
  out.end_station_px = station;
  out.tip_px = tip + std::max(0.0, station - 0.5 * std::sqrt(3.0) * r) * ahead;
  return out;
}

}  // namespace st::vision
