// Pipeline and conventions at the top of disc_detector.h.
#include "vision/instrument/disc_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vision/instrument/disc_reading.h"
#include "vision/instrument/split_roll.h"
#include "vision/poster/palette.h"

namespace st::vision {
namespace {

// Distance of a point to an ellipse, approximately: the radial miss in the ellipse's own frame times its
// smaller semi-axis. The ellipse's trigonometry is computed once, as RANSAC measures every point against it.
class EllipseDistance {
 public:
  explicit EllipseDistance(const cv::RotatedRect& e)
      : cx_(e.center.x), cy_(e.center.y), a_(0.5 * e.size.width), b_(0.5 * e.size.height),
        c_(std::cos(e.angle * M_PI / 180.0)), s_(std::sin(e.angle * M_PI / 180.0)) {}
  double operator()(const cv::Point2f& p) const {
    if (!(a_ > 1e-9) || !(b_ > 1e-9)) return 1e30;
    const double dx = p.x - cx_, dy = p.y - cy_;
    const double x = c_ * dx + s_ * dy, y = -s_ * dx + c_ * dy;
    return std::abs(std::hypot(x / a_, y / b_) - 1.0) * std::min(a_, b_);
  }

 private:
  double cx_, cy_, a_, b_, c_, s_;
};

// The ellipse through most points (the rim's) when some are the shaft's or a hand's edges: RANSAC over
// five-point fits with a fixed seed, refitted on the inliers within tol.
cv::RotatedRect RansacEllipse(const std::vector<cv::Point2f>& pts, double tol) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  // Hypotheses are scored on an even subsample of at most 100 points: an inlier share is known to a few
  // percent from that many, and the final fit uses every inlier.
  std::vector<cv::Point2f> scored;
  const size_t stride = (pts.size() + 99) / 100;
  for (size_t i = 0; i < pts.size(); i += stride) scored.push_back(pts[i]);
  cv::RotatedRect best = cv::fitEllipse(pts);
  auto count = [&](const cv::RotatedRect& e) {
    const EllipseDistance distance(e);
    int n = 0;
    for (const auto& p : scored) n += distance(p) < tol;
    return n;
  };
  int best_n = count(best);
  std::vector<cv::Point2f> sample(5);
  for (int it = 0; it < 80 && best_n < 0.9 * static_cast<double>(scored.size()); ++it) {
    for (auto& q : sample) q = pts[pick(rng)];
    const cv::RotatedRect e = cv::fitEllipse(sample);
    if (!(e.size.width > 0) || !(e.size.height > 0) || std::max(e.size.width, e.size.height) > 20 * std::min(e.size.width, e.size.height)) continue;
    if (const int n = count(e); n > best_n) best_n = n, best = e;
  }
  std::vector<cv::Point2f> inliers;
  const EllipseDistance distance(best);
  for (const auto& p : pts)
    if (distance(p) < tol) inliers.push_back(p);
  return inliers.size() >= 6 ? cv::fitEllipse(inliers) : best;
}

// A candidate's colour votes, with a sample of each colour's pixels for the roll.
struct Votes {
  disc::CodeVotes code;
  std::array<std::vector<cv::Point>, kPaletteSize> pixels;
  int area = 0;
};

}  // namespace

std::string DiscDetectorOptions::Check() const {
  if (!(min_chroma > 0 && min_chroma < 1)) return "min_chroma must be in (0, 1)";
  if (!(min_value > 0 && min_value < 1)) return "min_value must be in (0, 1)";
  if (min_area_px < 20) return "min_area_px must be at least 20";
  if (max_candidates < 1) return "max_candidates must be at least 1";
  if (!(max_palette_distance > 0)) return "max_palette_distance must be positive";
  if (!(min_vote_share > 0 && min_vote_share <= 1)) return "min_vote_share must be in (0, 1]";
  if (!(min_second_colour_share > 0 && min_second_colour_share < 0.5)) return "min_second_colour_share must be in (0, 0.5)";
  if (!(rim_dark_ratio > 0 && rim_dark_ratio < 1)) return "rim_dark_ratio must be in (0, 1)";
  if (!(max_rim_search_px > 2)) return "max_rim_search_px must exceed 2";
  if (!(min_rim_coverage > 0 && min_rim_coverage <= 1)) return "min_rim_coverage must be in (0, 1]";
  if (!(max_rms_px > 0)) return "max_rms_px must be positive";
  if (!(rim_width_mm >= 0)) return "rim_width_mm must not be negative";
  if (!(min_depth_mm > 0 && max_depth_mm > min_depth_mm)) return "need 0 < min_depth_mm < max_depth_mm";
  if (!(confident_stop > 0 && confident_stop <= 1)) return "confident_stop must be in (0, 1]";
  if (!(min_insertion_mm <= 0)) return "min_insertion_mm must not be positive (insertion 0 is the tip at the pivot)";
  if (track_rays < 16) return "track_rays must be at least 16";
  if (!(track_window_px > 0)) return "track_window_px must be positive";
  if (!(track_window_share >= 0 && track_window_share < 1)) return "track_window_share must be in [0, 1)";
  return pose.Check();
}

DiscDetector::DiscDetector(PinholeCamera camera, Eigen::Isometry3d trocar_from_camera, InstrumentCatalog catalog,
                           DiscDetectorOptions options)
    : camera_(std::move(camera)), trocar_from_camera_(trocar_from_camera), catalog_(std::move(catalog)), options_(options) {
  if (const std::string e = camera_.Check(); !e.empty()) throw std::invalid_argument("disc detector camera: " + e);
  if (catalog_.instruments.empty()) throw std::invalid_argument("disc detector: the instrument catalog is empty");
  if (const std::string e = options_.Check(); !e.empty()) throw std::invalid_argument("disc detector options: " + e);
  rays_ = NormalizedCoordinateMap(camera_);
  // Step 2's gate: along each subsampled pixel's ray, the smallest angle from the trocar axis of a point
  // within the depth range (32 depths, geometrically spaced, are finer than the disc's own angular size).
  cv::Mat feasible((camera_.height + 1) / 2, (camera_.width + 1) / 2, CV_8U, cv::Scalar(0));
  max_cone_rad_ = std::atan(std::sqrt(2.0) * std::tan(options_.pose.max_tilt_rad));
  const double cos_max_tilt = std::cos(max_cone_rad_);
  for (int v = 0; v < feasible.rows; ++v)
    for (int u = 0; u < feasible.cols; ++u) {
      const cv::Vec2f r = rays_.at<cv::Vec2f>(std::min(2 * v, camera_.height - 1), std::min(2 * u, camera_.width - 1));
      for (int i = 0; i < 32; ++i) {
        const double z = options_.min_depth_mm * std::pow(options_.max_depth_mm / options_.min_depth_mm, i / 31.0);
        const Eigen::Vector3d in_trocar = trocar_from_camera_ * Eigen::Vector3d(r[0] * z, r[1] * z, z);
        if (in_trocar.z() > 0 && in_trocar.z() >= cos_max_tilt * in_trocar.norm()) {
          feasible.at<std::uint8_t>(v, u) = 1;
          break;
        }
      }
    }
  cv::integral(feasible, centre_feasible_sum_, CV_32S);
}

DiscObservation DiscDetector::Detect(const cv::Mat& bgr, const cv::Rect& search_px) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.width || bgr.rows != camera_.height)
    throw std::invalid_argument("disc detector: the frame must be 8-bit BGR of the camera's size");
  const DiscDetectorOptions& o = options_;
  const cv::Vec3d white = disc::EstimateWhite(bgr);
  const disc::BalancedImage balanced(bgr, white, o);
  const disc::PaletteVoter voter(white, o.max_palette_distance);
  // The searched region, on even coordinates so that it maps onto whole pixels of the coarse grid.
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  cv::Rect region = search_px.area() > 0 ? (search_px & image) : image;
  if (region.area() == 0) return {};
  region = cv::Rect(cv::Point(region.x & ~1, region.y & ~1), region.br()) & image;

  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  for (int v = region.y; v < region.y + region.height; ++v) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(v);
    std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = region.x; u < region.x + region.width; ++u) m[u] = balanced.Marker(in[u]) ? 255 : 0;
  }
  // Two complementary halves mix to grey along the split line, cutting the disc in two; a closing of
  // 1 px bridges it (the black rim, wider than that at 200 mm, still separates the disc from its surroundings).
  cv::Mat closed;
  cv::morphologyEx(mask(region), closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  // Components on the 2x subsampled mask (a quarter of the work; the closing made discs solid, so
  // sampling every other pixel keeps them whole), largest first, gated by where a disc centre can be.
  cv::Mat coarse(centre_feasible_sum_.rows - 1, centre_feasible_sum_.cols - 1, CV_8U, cv::Scalar(0)), coarse_labels, stats, centroids;
  for (int v = 0; 2 * v < closed.rows; ++v) {
    const std::uint8_t* in = closed.ptr<std::uint8_t>(2 * v);
    std::uint8_t* out = coarse.ptr<std::uint8_t>(region.y / 2 + v) + region.x / 2;
    for (int u = 0; 2 * u < closed.cols; ++u) out[u] = in[2 * u];
  }
  const int n = cv::connectedComponentsWithStats(coarse, coarse_labels, stats, centroids, 8, CV_32S);
  std::vector<int> order;
  for (int k = 1; k < n; ++k) {
    if (4 * stats.at<int>(k, cv::CC_STAT_AREA) < o.min_area_px) continue;
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const int x0 = std::max(0, stats.at<int>(k, cv::CC_STAT_LEFT) - w / 2), y0 = std::max(0, stats.at<int>(k, cv::CC_STAT_TOP) - h / 2);
    const int x1 = std::min(coarse.cols, stats.at<int>(k, cv::CC_STAT_LEFT) + w + w / 2);
    const int y1 = std::min(coarse.rows, stats.at<int>(k, cv::CC_STAT_TOP) + h + h / 2);
    const auto& sum = centre_feasible_sum_;
    if (sum.at<int>(y1, x1) - sum.at<int>(y0, x1) - sum.at<int>(y1, x0) + sum.at<int>(y0, x0) > 0) order.push_back(k);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA); });
  if (order.size() > static_cast<size_t>(o.max_candidates)) order.resize(static_cast<size_t>(o.max_candidates));

  const Eigen::Isometry3d camera_from_trocar = trocar_from_camera_.inverse();

  DiscObservation best;
  for (const int k : order) {
    const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP), stats.at<int>(k, cv::CC_STAT_WIDTH),
                       stats.at<int>(k, cv::CC_STAT_HEIGHT));  // on the coarse grid: full-resolution pixel (2u, 2v)
    // 2. Colour votes.
    Votes votes;
    for (int v = box.y; v < box.y + box.height; ++v) {
      const int* lab = coarse_labels.ptr<int>(v);
      const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(2 * v);
      const std::uint8_t* marker = mask.ptr<std::uint8_t>(2 * v);
      for (int u = box.x; u < box.x + box.width; ++u) {
        if (lab[u] != k) continue;
        ++votes.area;
        if (!marker[2 * u]) continue;
        const int colour = voter.Vote(in[2 * u]);
        if (colour < 0) continue;
        ++votes.code.count[static_cast<size_t>(colour)];
        votes.pixels[static_cast<size_t>(colour)].emplace_back(2 * u, 2 * v);
      }
    }
    int c0 = -1, c1 = -1, voted = 0;
    bool two = false;
    if (!votes.code.Decide(votes.area, o, &c0, &c1, &two, &voted)) continue;
    const std::optional<CatalogInstrument> instrument = catalog_.find(c0, c1);
    if (!instrument) continue;
    const double edge_radius = instrument->marker_radius_mm - o.rim_width_mm;

    // 3. Rim edge points along rays from the component's centre.
    cv::Mat component = (coarse_labels(box) == k);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(component, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, box.tl());
    if (contours.empty()) continue;
    const auto& coarse_contour = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
    // Up to 400 contour points at full resolution, two per coarse step, as the rim's rays start there.
    std::vector<cv::Point2d> contour;
    for (size_t i = 0; i < coarse_contour.size(); ++i) {
      const cv::Point2d a = 2.0 * cv::Point2d(coarse_contour[i]), b = 2.0 * cv::Point2d(coarse_contour[(i + 1) % coarse_contour.size()]);
      contour.push_back(a);
      contour.push_back(0.5 * (a + b));
    }
    const size_t step = std::max<size_t>(1, contour.size() / 400);
    std::vector<Eigen::Vector2d> edges_px, rays;
    // Edges along rays from a centre: first the component's centroid, then (second pass) the fitted
    // disc centre, whose rays meet the rim squarely even when a hand or the shaft skews the centroid.
    auto extract = [&](const Eigen::Vector2d& centre) {
      edges_px.clear();
      rays.clear();
      for (size_t i = 0; i < contour.size(); i += step) {
        const Eigen::Vector2d p(contour[i].x, contour[i].y);
        const Eigen::Vector2d d = p - centre;
        if (d.norm() < 3) continue;
        if (p.x() < 1 || p.y() < 1 || p.x() > bgr.cols - 2 || p.y() > bgr.rows - 2) continue;  // cut by the image border
        // The contour comes from the 2x subsampled mask, up to 2 px outside the face's true boundary.
        if (const auto e = disc::RimEdge(balanced, p, d.normalized(), 4.0, o)) {
          edges_px.push_back(*e);
          rays.push_back(disc::RayAt(rays_, edges_px.back().x(), edges_px.back().y()));
        }
      }
    };
    std::optional<DiscPoseFit> fit;
    Eigen::Vector2d centre(2 * centroids.at<double>(k, 0), 2 * centroids.at<double>(k, 1));
    for (int pass = 0; pass < 2; ++pass) {
      extract(centre);
      if (rays.size() < 12) break;
      // 4. Pose, from the ellipse of the rim in normalised coordinates.
      std::vector<cv::Point2f> scaled;
      for (const auto& r : rays) scaled.emplace_back(static_cast<float>(1000 * r.x()), static_cast<float>(1000 * r.y()));
      const cv::RotatedRect ellipse = RansacEllipse(scaled, 1.5e3 / camera_.fx);
      const double semi_major = 0.5e-3 * std::max(ellipse.size.width, ellipse.size.height);
      if (!(semi_major > 1e-4)) break;
      const Eigen::Vector3d init = Eigen::Vector3d(1e-3 * ellipse.center.x, 1e-3 * ellipse.center.y, 1.0) * (edge_radius / semi_major);
      // A candidate whose ellipse puts the disc centre far outside the reachable cone (twice its angle,
      // as the ellipse centre and size only approximate the disc's) or depth range is not fitted at all.
      const Eigen::Vector3d init_in_trocar = trocar_from_camera_ * init;
      if (init.z() < 0.5 * o.min_depth_mm || init.z() > 2 * o.max_depth_mm ||
          !(init_in_trocar.z() > 0) || std::acos(std::clamp(init_in_trocar.normalized().z(), -1.0, 1.0)) > 2 * max_cone_rad_)
        break;
      const auto pass_fit = FitDiscPose(rays, edge_radius, camera_from_trocar, init, camera_.fx, o.pose);
      if (!pass_fit) break;
      fit = pass_fit;
      const Eigen::Vector3d u_t = Eigen::Vector3d(std::tan(fit->tilt_x_rad), std::tan(fit->tilt_y_rad), 1.0).normalized();
      const Eigen::Vector3d c = camera_from_trocar * (fit->s_mm * u_t);
      if (c.z() < 1) break;
      const Eigen::Vector2d fitted_centre = camera_.project(c);
      // Rays from a centre off the fitted one by d meet the rim at most d / radius off square, and a
      // half-level crossing along a slanted ray still lies on the edge: a second extraction only pays when
      // the centroid was skewed (a hand, the shaft, the image border) by a tenth of the radius or more.
      if ((fitted_centre - centre).norm() < std::max(1.0, 0.1 * semi_major * camera_.fx)) break;
      centre = fitted_centre;
    }
    if (!fit || fit->rms_px > o.max_rms_px) continue;

    std::optional<DiscObservation> geometry = disc::GeometryFromFit(*fit, edges_px, *instrument, camera_from_trocar, camera_, o);
    if (!geometry) continue;
    DiscObservation& obs = *geometry;
    obs.colour0 = c0;
    obs.colour1 = c1;
    const Eigen::Vector3d c_cam = camera_from_trocar * obs.disc_centre_in_trocar;
    const Eigen::Vector3d u_cam = camera_from_trocar.linear() * obs.axis_u_in_trocar;
    // 5. Roll from the two halves on the disc plane.
    if (two) {
      Eigen::Vector3d e0, e1;
      disc::DiscPlaneBasis(camera_from_trocar, u_cam, &e0, &e1);
      // Angles of the two colours' pixels about the centre on the disc plane (split_roll.h).
      std::vector<SplitPixel> angles;
      for (const int colour : {c0, c1}) {
        const auto& pts = votes.pixels[static_cast<size_t>(colour)];
        const size_t stride = std::max<size_t>(1, pts.size() / 800);
        for (size_t j = 0; j < pts.size(); j += stride) {
          const cv::Vec2f r = rays_.at<cv::Vec2f>(pts[j].y, pts[j].x);
          const Eigen::Vector3d ray(r[0], r[1], 1.0);
          const double den = ray.dot(u_cam);
          if (std::abs(den) < 1e-9) continue;
          const Eigen::Vector3d q = ray * (c_cam.dot(u_cam) / den) - c_cam;
          if (q.norm() > instrument->marker_radius_mm || q.norm() < 0.15 * instrument->marker_radius_mm) continue;
          angles.push_back({std::atan2(q.dot(e1), q.dot(e0)), colour == c0});
        }
      }
      if (angles.size() >= 20) obs.roll_rad = SplitRoll(angles);
    }
    obs.confidence = disc::ReadingConfidence(obs.rim_coverage, static_cast<double>(voted) / std::max(1, votes.area), obs.rms_px, o);
    if (obs.confidence > best.confidence) best = obs;
    if (best.confidence >= o.confident_stop) break;  // the smaller candidates left cannot beat a clear disc
  }
  return best;
}

cv::Rect DiscDetector::SearchAround(const DiscObservation& obs, double scale, double margin_px) const {
  if (!obs.present || !obs.instrument) return {};
  const Eigen::Vector3d c = trocar_from_camera_.inverse() * obs.disc_centre_in_trocar;
  const double radius_mm = obs.instrument->marker_radius_mm;
  // The disc seen obliquely is no wider than a sphere of its radius.
  const double radius_px = camera_.fx * radius_mm / std::max(c.z() - radius_mm, 1.0);
  const double half = std::min(scale * radius_px + margin_px, 4.0 * (camera_.width + camera_.height));
  const cv::Point tl(static_cast<int>(std::floor(obs.disc_centre_px.x() - half)), static_cast<int>(std::floor(obs.disc_centre_px.y() - half)));
  const cv::Point br(static_cast<int>(std::ceil(obs.disc_centre_px.x() + half)), static_cast<int>(std::ceil(obs.disc_centre_px.y() + half)));
  return cv::Rect(tl, br) & cv::Rect(0, 0, camera_.width, camera_.height);
}

Eigen::Vector3d TipInRoom(const Eigen::Isometry3d& room_from_camera, const Eigen::Isometry3d& trocar_from_camera,
                          const Eigen::Vector3d& tip_in_trocar) {
  return room_from_camera * (trocar_from_camera.inverse() * tip_in_trocar);
}

}  // namespace st::vision
