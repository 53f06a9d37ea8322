#include "vision/render/standard_conditions.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vision/geometry/ceiling_pose.h"

namespace st::vision {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

Eigen::Isometry3d RandomStandardPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> depth(1100, 1700), radius(0, 300), angle(-M_PI, M_PI), tilt(-20, 20);
  const double r = radius(rng), phi = angle(rng);
  return LookingUpPose({r * std::cos(phi), r * std::sin(phi), depth(rng)}, angle(rng), tilt(rng) * kDeg, tilt(rng) * kDeg);
}

std::vector<Eigen::Isometry3d> StandardTrajectory(std::mt19937& rng, int frames) {
  // Centre, yaw and tilts move as slow sinusoids around a random start, each clamped to its range.
  std::uniform_real_distribution<double> depth(1200, 1600), radius(0, 200), angle(-M_PI, M_PI), tilt(-12, 12),
      phase(0, 2 * M_PI), rate(0.4, 1.4);
  const double r = radius(rng), phi = angle(rng);
  const Eigen::Vector3d centre0(r * std::cos(phi), r * std::sin(phi), depth(rng));
  const double yaw0 = angle(rng), tx0 = tilt(rng), ty0 = tilt(rng);
  double ph[6], w[6];
  for (int i = 0; i < 6; ++i) {
    ph[i] = phase(rng);
    w[i] = rate(rng);
  }
  std::vector<Eigen::Isometry3d> out;
  out.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const double s = f / 30.0;
    Eigen::Vector3d c = centre0 + Eigen::Vector3d(80 * std::sin(w[0] * s + ph[0]), 80 * std::sin(w[1] * s + ph[1]),
                                                  80 * std::sin(w[2] * s + ph[2]));
    const double rr = std::hypot(c.x(), c.y());
    if (rr > 300) c.head<2>() *= 300 / rr;
    c.z() = std::clamp(c.z(), 1100.0, 1700.0);
    const double tx = std::clamp(tx0 + 8 * std::sin(w[3] * s + ph[3]), -20.0, 20.0);
    const double ty = std::clamp(ty0 + 8 * std::sin(w[4] * s + ph[4]), -20.0, 20.0);
    const double yaw = yaw0 + 0.3 * std::sin(w[5] * s + ph[5]);
    out.push_back(LookingUpPose(c, yaw, tx * kDeg, ty * kDeg));
  }
  return out;
}

ImagingOptions StandardImaging(std::mt19937& rng) {
  std::uniform_real_distribution<double> gain(0.6, 1.2);
  ImagingOptions o;
  o.gain = gain(rng);
  o.noise_sigma = 3.0;
  o.blur_sigma_px = 0.7;
  o.jpeg_quality = 85;
  o.noise_seed = rng();
  return o;
}

TrocarFrameSpec StandardFrameSpec(const Eigen::Isometry3d& room_from_camera, std::mt19937& rng) {
  TrocarFrameSpec spec;
  spec.room_from_camera = room_from_camera;
  spec.imaging = StandardImaging(rng);
  spec.occluders = RandomOccluders(rng(), 2, 30, 160, 640, 480);
  return spec;
}

void ObstructAllBut(cv::Mat& bgr, const std::vector<std::vector<cv::Point>>& visible_regions, std::mt19937& rng) {
  cv::Mat keep = cv::Mat::zeros(bgr.size(), CV_8U);
  for (const auto& region : visible_regions) {
    std::vector<cv::Point> hull;
    cv::convexHull(region, hull);
    cv::fillConvexPoly(keep, hull, 255);
  }
  // A margin of paper around the kept crosses, as a gap between heads and arms would leave.
  cv::dilate(keep, keep, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(21, 21)));
  cv::Mat clutter(bgr.size(), CV_8UC3);
  cv::RNG noise(rng());
  noise.fill(clutter, cv::RNG::NORMAL, cv::Scalar(70, 80, 95), cv::Scalar(18, 18, 18));
  cv::GaussianBlur(clutter, clutter, cv::Size(0, 0), 3.0);
  clutter.copyTo(bgr, ~keep);
}

}  // namespace st::vision
