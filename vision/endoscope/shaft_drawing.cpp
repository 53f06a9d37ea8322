#include "vision/endoscope/shaft_drawing.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

Eigen::Vector2d Project(const PinholeCamera& c, const Eigen::Vector3d& p) {
  return Eigen::Vector2d(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
}

// The two tangent lines (3D) of the cylinder as (point, direction): point on the line nearest the tip.
bool TangentLines(const DrawnShaft& s, std::array<Eigen::Vector3d, 2>& points, Eigen::Vector3d& e) {
  e = s.dir_to_handle.normalized();
  const Eigen::Vector3d p0 = s.tip_in_camera_mm - s.tip_in_camera_mm.dot(e) * e;  // axis point nearest C
  const double d = p0.norm();
  if (!(d > s.radius_mm)) return false;
  const Eigen::Vector3d u = p0 / d, w = e.cross(u);
  const double ca = s.radius_mm / d, sa = std::sqrt(1 - ca * ca);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d n = ca * u + (k == 0 ? sa : -sa) * w;  // n . p0 = radius: tangent plane normal
    // Tangent point in the cross-section through the tip.
    points[static_cast<size_t>(k)] = s.tip_in_camera_mm - s.radius_mm * n;
  }
  return true;
}

}  // namespace

cv::Mat DrawTissueBackground(cv::Size size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  cv::Mat small(std::max(4, size.height / 16), std::max(4, size.width / 16), CV_8UC3);
  std::uniform_int_distribution<int> b(30, 70), g(40, 90), r(150, 220);
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x) small.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(b(rng)), static_cast<uchar>(g(rng)), static_cast<uchar>(r(rng)));
  }
  cv::Mat out;
  cv::resize(small, out, size, 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(out, out, cv::Size(0, 0), size.width / 80.0);
  cv::Mat noise(size, CV_8UC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::Mat signed_noise;
  noise.convertTo(signed_noise, CV_16SC3);
  cv::Mat sum;
  out.convertTo(sum, CV_16SC3);
  sum += signed_noise;
  sum.convertTo(out, CV_8UC3);
  return out;
}

bool ShaftSilhouette(const PinholeCamera& camera, const DrawnShaft& s, std::array<ImageLine, 2>& borders) {
  std::array<Eigen::Vector3d, 2> points;
  Eigen::Vector3d e;
  if (!TangentLines(s, points, e)) return false;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d a = points[static_cast<size_t>(k)], b = a + 0.1 * s.length_mm * e;
    if (a.z() <= 0 || b.z() <= 0) return false;
    const Eigen::Vector2d pa = Project(camera, a), pb = Project(camera, b);
    if ((pb - pa).norm() < 1e-9) return false;
    borders[static_cast<size_t>(k)].point_px = pa;
    borders[static_cast<size_t>(k)].dir = (pb - pa).normalized();
  }
  return true;
}

Eigen::Vector2d DrawShaft(cv::Mat& bgr, const PinholeCamera& camera, const DrawnShaft& s) {
  std::array<Eigen::Vector3d, 2> points;
  Eigen::Vector3d e;
  if (!TangentLines(s, points, e)) throw std::invalid_argument("DrawShaft: the camera is inside the shaft");
  // Keep the handle end in front of the camera.
  double length = s.length_mm;
  for (const auto& p : points) {
    if (e.z() < 0) length = std::min(length, 0.95 * (p.z() - 1.0) / -e.z());
  }
  // Coverage by 8x supersampling: a pixel of the 8x grid is inside when its centre is, and the area
  // average is the pixel's share of the silhouette (OpenCV's anti-aliased fill widens edges by ~0.5 px;
  // its plain fill includes boundary pixels, half a fine pixel, 1/16 px here).
  constexpr int kSuper = 8;
  auto fine = [&](const Eigen::Vector2d& p) {
    // Pixel x of the frame covers fine pixels [8x, 8x + 8); fine pixel centres sit at integers + 0.5.
    const Eigen::Vector2d q = kSuper * (p + Eigen::Vector2d(0.5, 0.5)) - Eigen::Vector2d(0.5, 0.5);
    return cv::Point(static_cast<int>(std::lround(q.x() * 16)), static_cast<int>(std::lround(q.y() * 16)));
  };
  const cv::Point poly[4] = {fine(Project(camera, points[0])), fine(Project(camera, points[0] + length * e)),
                             fine(Project(camera, points[1] + length * e)), fine(Project(camera, points[1]))};
  cv::Mat mask = cv::Mat::zeros(bgr.rows * kSuper, bgr.cols * kSuper, CV_8U);
  cv::fillConvexPoly(mask, poly, 4, cv::Scalar(255), cv::LINE_8, 4);
  cv::Mat alpha;
  cv::resize(mask, alpha, bgr.size(), 0, 0, cv::INTER_AREA);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* a = alpha.ptr<uchar>(y);
    cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (!a[x]) continue;
      const double w = a[x] / 255.0;
      for (int k = 0; k < 3; ++k) p[x][k] = cv::saturate_cast<uchar>((1 - w) * p[x][k] + w * s.bgr[k]);
    }
  }
  return Project(camera, s.tip_in_camera_mm);
}

}  // namespace st::vision
