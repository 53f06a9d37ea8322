// DiscDetector::Refine, the tracking read (disc_detector.h).
//
// The last reading gives the disc's centre c and axis u in the camera frame; the rim's inner edge is the
// circle c + r (cos a e0 + sin a e1), r = marker radius - rim width, (e0, e1) the disc plane's basis. Each
// of track_rays points of that circle is projected with the camera's distortion, and the image direction
// of the circle's radius there is the line along which the face-to-rim fall is searched, by the same
// profile test as Detect's, from a window inside the predicted rim. The pose is fitted from the last one
// (FitDiscPose, robust then least squares), and the colours are read at a polar grid of points on the
// fitted disc: three rings, each rotated by a third of the angular step, so that the split line's
// angle is resolved to a third of that step.
#include <cmath>

#include "vision/instrument/disc_detector.h"
#include "vision/instrument/disc_reading.h"
#include "vision/instrument/split_roll.h"

namespace st::vision {

DiscObservation DiscDetector::Refine(const cv::Mat& bgr, const DiscObservation& last) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.width || bgr.rows != camera_.height)
    throw std::invalid_argument("disc detector: the frame must be 8-bit BGR of the camera's size");
  if (!last.present || !last.instrument) return {};
  const DiscDetectorOptions& o = options_;
  const CatalogInstrument& instrument = *last.instrument;
  const Eigen::Isometry3d camera_from_trocar = trocar_from_camera_.inverse();
  const Eigen::Vector3d last_centre = camera_from_trocar * last.disc_centre_in_trocar;
  const Eigen::Vector3d last_u = camera_from_trocar.linear() * last.axis_u_in_trocar;
  if (!(last_centre.z() > o.min_depth_mm)) return {};
  const double edge_radius = instrument.marker_radius_mm - o.rim_width_mm;

  const cv::Vec3d white = disc::EstimateWhite(bgr);
  const disc::BalancedImage balanced(bgr, white, o);
  Eigen::Vector3d e0, e1;
  disc::DiscPlaneBasis(camera_from_trocar, last_u, &e0, &e1);

  // 1. Rim edges near the predicted rim.
  std::vector<Eigen::Vector2d> edges_px, rays;
  edges_px.reserve(static_cast<size_t>(o.track_rays));
  rays.reserve(static_cast<size_t>(o.track_rays));
  const Eigen::Vector2d centre_px = camera_.project(last_centre);
  for (int k = 0; k < o.track_rays; ++k) {
    const double a = 2 * M_PI * k / o.track_rays;
    const Eigen::Vector3d radial = std::cos(a) * e0 + std::sin(a) * e1;
    const Eigen::Vector3d on_rim = last_centre + edge_radius * radial, within = last_centre + 0.8 * edge_radius * radial;
    if (on_rim.z() < 1 || within.z() < 1) continue;
    const Eigen::Vector2d p = camera_.project(on_rim), q = camera_.project(within);
    const Eigen::Vector2d d = p - q;
    if (d.norm() < 0.5) continue;
    const double inside = o.track_window_px + o.track_window_share * (p - centre_px).norm();
    const Eigen::Vector2d start = p - inside * d.normalized();
    if (!balanced.Inside(start.x(), start.y()) || !balanced.Inside(p.x(), p.y())) continue;
    // The search starts on the disc's face: a start on the shaft, a hand or the ceiling (the disc shrank
    // or moved more than the window) gives no edge of this rim.
    if (!balanced.Marker(bgr.at<cv::Vec3b>(static_cast<int>(std::lround(start.y())), static_cast<int>(std::lround(start.x())))))
      continue;
    if (const auto e = disc::RimEdge(balanced, p, d.normalized(), inside, o)) {
      edges_px.push_back(*e);
      rays.push_back(disc::RayAt(rays_, e->x(), e->y()));
    }
  }
  if (rays.size() < 12) return {};
  const auto fit = FitDiscPose(rays, edge_radius, camera_from_trocar, last_centre, camera_.fx, o.pose);
  if (!fit || fit->rms_px > o.max_rms_px) return {};
  std::optional<DiscObservation> geometry = disc::GeometryFromFit(*fit, edges_px, instrument, camera_from_trocar, camera_, o);
  if (!geometry) return {};
  DiscObservation& obs = *geometry;

  // 2. Colours on the fitted disc.
  const Eigen::Vector3d centre = camera_from_trocar * obs.disc_centre_in_trocar;
  const Eigen::Vector3d u = camera_from_trocar.linear() * obs.axis_u_in_trocar;
  disc::DiscPlaneBasis(camera_from_trocar, u, &e0, &e1);
  const disc::PaletteVoter voter(white, o.max_palette_distance);
  constexpr int kRings = 3, kPerRing = 120;
  constexpr double kInner = 0.25, kOuter = 0.85;  // of the face's radius: clear of the shaft's root and the rim
  disc::CodeVotes votes;
  std::vector<std::pair<double, int>> voted;  // angle on the disc plane, colour
  voted.reserve(kRings * kPerRing);
  int marker = 0;
  for (int ring = 0; ring < kRings; ++ring) {
    const double rho = edge_radius * (kInner + (kOuter - kInner) * ring / (kRings - 1));
    for (int k = 0; k < kPerRing; ++k) {
      const double a = 2 * M_PI * (k + static_cast<double>(ring) / kRings) / kPerRing;
      const Eigen::Vector3d point = centre + rho * (std::cos(a) * e0 + std::sin(a) * e1);
      if (point.z() < 1) continue;
      const Eigen::Vector2d px = camera_.project(point);
      const int x = static_cast<int>(std::lround(px.x())), y = static_cast<int>(std::lround(px.y()));
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const cv::Vec3b& pixel = bgr.at<cv::Vec3b>(y, x);
      if (!balanced.Marker(pixel)) continue;
      ++marker;
      const int colour = voter.Vote(pixel);
      if (colour < 0) continue;
      ++votes.count[static_cast<size_t>(colour)];
      voted.emplace_back(std::remainder(a, 2 * M_PI), colour);
    }
  }
  int c0 = -1, c1 = -1, chosen = 0;
  bool two = false;
  if (!votes.Decide(marker, o, &c0, &c1, &two, &chosen)) return {};
  if (c0 != last.colour0 || c1 != last.colour1) return {};
  obs.colour0 = c0;
  obs.colour1 = c1;
  if (two) {
    std::vector<SplitPixel> angles;
    for (const auto& [a, colour] : voted)
      if (colour == c0 || colour == c1) angles.push_back({a, colour == c0});
    if (angles.size() >= 20) obs.roll_rad = SplitRoll(angles);
  }
  obs.confidence = disc::ReadingConfidence(obs.rim_coverage, static_cast<double>(chosen) / std::max(1, marker), obs.rms_px, o);
  return obs;
}

}  // namespace st::vision
