#include "vision/trocar/cross_target.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vision/colour/palette_match.h"
#include "vision/poster/palette.h"

namespace st::vision {

std::string CrossTargetOptions::Check() const {
  if (!(min_distance_mm > 0 && max_distance_mm > min_distance_mm)) return "distance range must be 0 < min < max";
  if (!(dark_ratio > 0 && dark_ratio < 1)) return "dark_ratio must be in (0, 1)";
  if (!(local_window_fraction > 0 && local_window_fraction <= 1)) return "local_window_fraction must be in (0, 1]";
  if (!(max_colour_distance > 0) || !(min_colour_margin >= 0)) return "colour thresholds must be positive";
  if (!(min_span_px > 0)) return "min_span_px must be positive";
  if (max_tracked_crosses < 1) return "max_tracked_crosses must be positive";
  if (edges.stations < 2 || edges.min_stations < 2 || edges.min_stations > edges.stations)
    return "edge stations must satisfy 2 <= min_stations <= stations";
  if (!(edges.centroid_half_width_px > 0 && edges.centroid_half_width_px <= edges.search_px))
    return "edge centroid_half_width_px must be in (0, search_px]";
  if (!(edges.corner_clearance >= 0 && edges.corner_clearance < 0.5)) return "edge corner_clearance must be in [0, 0.5)";
  return "";
}

namespace {

std::array<int, 4> Necklace(const std::array<int, 4>& arms) {
  std::array<int, 4> best = arms;
  for (int r = 1; r < 4; ++r) {
    const std::array<int, 4> rotated = {arms[r % 4], arms[(r + 1) % 4], arms[(r + 2) % 4], arms[(r + 3) % 4]};
    best = std::min(best, rotated);
  }
  return best;
}

// min(B, G, R) of a BGR region: every printed part of a cross (outline and colour patches alike) is dark
// in at least one channel, the paper in none, so the silhouette comes out solid and its outer boundary
// is a clean paper-to-ink step whatever the colour of the light.
void MinChannel(const cv::Mat& bgr, cv::Mat& out) {
  out.create(bgr.rows, bgr.cols, CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* src = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* dst = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, src += 3) dst[x] = std::min(src[0], std::min(src[1], src[2]));
  }
}

cv::Vec3d BoxMean(const cv::Mat& bgr, const Eigen::Vector2d& c, int radius) {
  const int x0 = std::max(0, static_cast<int>(std::lround(c.x())) - radius);
  const int y0 = std::max(0, static_cast<int>(std::lround(c.y())) - radius);
  const int x1 = std::min(bgr.cols - 1, static_cast<int>(std::lround(c.x())) + radius);
  const int y1 = std::min(bgr.rows - 1, static_cast<int>(std::lround(c.y())) + radius);
  cv::Vec3d sum(0, 0, 0);
  int n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x, ++n) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      sum += cv::Vec3d(p[0], p[1], p[2]);
    }
  return n ? sum / n : sum;
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

CrossTarget::CrossTarget(PosterMap map, CrossTargetOptions options) : map_(std::move(map)), options_(std::move(options)) {
  if (const std::string p = map_.Check(); !p.empty()) throw std::invalid_argument("poster map: " + p);
  if (const std::string p = options_.Check(); !p.empty()) throw std::invalid_argument("cross target: " + p);
  if (map_.crosses.empty()) throw std::invalid_argument("poster map has no crosses");
  for (const auto& cross : map_.crosses) {
    std::map<std::string, Eigen::Vector3d> by_name;
    for (const auto& f : cross.features) by_name[f.name] = f.p_in_room;
    std::array<Eigen::Vector3d, 12> s;
    for (int k = 0; k < 4; ++k) {
      const std::string arm = "arm" + std::to_string(k);
      s[3 * k] = by_name.at(arm + "_end_cw");
      s[3 * k + 1] = by_name.at(arm + "_end_ccw");
      s[3 * k + 2] = by_name.at("corner" + std::to_string(k));
    }
    silhouettes_.push_back(s);
    crosses_by_code_[Necklace(cross.arm_colours)].push_back(cross.id);
  }
}

std::vector<DetectedCross> CrossTarget::DetectCrosses(const cv::Mat& image, const PinholeCamera& camera) const {
  std::vector<DetectedCross> found;
  if (image.empty() || image.type() != CV_8UC3) return found;
  cv::Mat minc, local, dark;
  MinChannel(image, minc);
  int window = static_cast<int>(options_.local_window_fraction * image.cols) | 1;
  window = std::max(window, 15);
  cv::blur(minc, local, cv::Size(window, window));
  local.convertTo(local, CV_8U, options_.dark_ratio);
  cv::compare(minc, local, dark, cv::CMP_LT);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(dark, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);

  // Expected span of a cross in pixels over the distance range, with slack for tilt and distortion.
  const double size_mm = map_.crosses.front().size_mm;
  const double f = 0.5 * (camera.fx + camera.fy);
  const double min_span = std::max(10.0, 0.6 * f * size_mm / options_.max_distance_mm);
  const double max_span = 1.4 * f * size_mm / options_.min_distance_mm;
  const auto& geometry = map_.crosses.front();
  const double a = 0.5 * geometry.size_mm, w = 0.5 * geometry.arm_width_mm, t = geometry.outline_mm;
  const double patch_fraction = (a - t - w) / (2 * (a - w));  // patch centre between the corner line and the end

  for (const auto& contour : contours) {
    const cv::Rect box = cv::boundingRect(contour);
    const double span = std::max(box.width, box.height);
    if (span < min_span || span > max_span) continue;
    if (box.x < 2 || box.y < 2 || box.x + box.width > image.cols - 2 || box.y + box.height > image.rows - 2) continue;
    std::vector<cv::Point> poly;
    bool is_cross = false;
    std::array<Eigen::Vector2d, 12> v;
    for (double eps_fraction : {0.04, 0.06, 0.03, 0.08}) {
      cv::approxPolyDP(contour, poly, eps_fraction * span, true);
      if (poly.size() != 12) continue;
      for (int i = 0; i < 12; ++i) v[i] = Eigen::Vector2d(poly[i].x, poly[i].y);
      is_cross = true;
      break;
    }
    if (!is_cross) continue;
    // Printed-face counter-clockwise order is negative signed area in image coordinates (y down).
    double area2 = 0;
    for (int i = 0; i < 12; ++i) area2 += Cross2(v[i], v[(i + 1) % 12]);
    if (area2 > 0) std::reverse(v.begin(), v.end());
    // Convexity pattern: 4 concave vertices, one every third.
    std::array<bool, 12> concave{};
    int n_concave = 0;
    for (int i = 0; i < 12; ++i) {
      const double turn = Cross2(v[i] - v[(i + 11) % 12], v[(i + 1) % 12] - v[i]);
      concave[i] = turn > 0;  // with negative-area order, convex corners turn negatively
      n_concave += concave[i];
    }
    if (n_concave != 4) continue;
    int phase = -1;
    for (int p = 0; p < 3; ++p)
      if (concave[p] && concave[p + 3] && concave[p + 6] && concave[p + 9]) phase = p;
    if (phase < 0) continue;
    // Rotate so that concave vertices sit at 2, 5, 8, 11.
    std::array<Eigen::Vector2d, 12> ordered;
    for (int i = 0; i < 12; ++i) ordered[i] = v[(i + phase + 1) % 12];
    // Shape: the four arms about equally long, the end edges about as long as the arm is wide.
    const Eigen::Vector2d centre = 0.25 * (ordered[2] + ordered[5] + ordered[8] + ordered[11]);
    std::array<double, 4> arm_len{};
    bool shaped = true;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d end = 0.5 * (ordered[3 * j] + ordered[3 * j + 1]);
      arm_len[j] = (end - centre).norm();
      const double width = (ordered[3 * j + 1] - ordered[3 * j]).norm();
      if (width < 0.3 * arm_len[j] * (2 * w / a) || width > 2.5 * arm_len[j] * (2 * w / a)) shaped = false;
    }
    const auto [mn, mx] = std::minmax_element(arm_len.begin(), arm_len.end());
    if (!shaped || *mn < 0.45 * *mx) continue;

    // Colours: arm patches against the paper just outside the cross.
    std::array<cv::Vec3d, 4> paper;
    for (int j = 0; j < 4; ++j) paper[j] = BoxMean(image, centre + 1.7 * (ordered[3 * j + 2] - centre), 1);
    cv::Vec3d white;
    for (int c = 0; c < 3; ++c) {
      std::array<double, 4> ch = {paper[0][c], paper[1][c], paper[2][c], paper[3][c]};
      std::sort(ch.begin(), ch.end());
      white[c] = 0.5 * (ch[1] + ch[2]);
    }
    double distance[4][kPaletteSize];
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d end = 0.5 * (ordered[3 * j] + ordered[3 * j + 1]);
      const Eigen::Vector2d base = 0.5 * (ordered[(3 * j + 11) % 12] + ordered[3 * j + 2]);
      const Eigen::Vector2d patch = base + patch_fraction * (end - base);
      const double arm_width_px = (ordered[3 * j + 1] - ordered[3 * j]).norm();
      const cv::Vec3d colour = BoxMean(image, patch, std::max(0, static_cast<int>(0.15 * arm_width_px)));
      for (int c = 0; c < kPaletteSize; ++c) distance[j][c] = PaletteDistance(colour, white, c);
    }
    // Best (code, rotation) against every printed code; a code printed more than once is ambiguous here.
    double best = 1e9, second = 1e9;
    int best_id = -1, best_shift = 0;
    bool best_unique = false;
    for (const auto& [necklace, ids] : crosses_by_code_) {
      const auto& arms = map_.crosses[ids.front()].arm_colours;
      for (int s = 0; s < 4; ++s) {
        double cost = 0;
        for (int m = 0; m < 4; ++m) cost += distance[(m + s) % 4][arms[m]];
        cost /= 4;
        if (cost < best) {
          second = best;
          best = cost;
          best_id = ids.front();
          best_shift = s;
          best_unique = ids.size() == 1;
        } else if (cost < second) {
          second = cost;
        }
      }
    }
    if (!best_unique || best > options_.max_colour_distance || second - best < options_.min_colour_margin) continue;

    // Corners in the map's silhouette order: observed arm j is the cross's arm (j - shift) mod 4.
    std::array<Eigen::Vector2d, 12> approx;
    for (int j = 0; j < 4; ++j) {
      const int m = (j - best_shift + 4) % 4;
      for (int q = 0; q < 3; ++q) approx[3 * m + q] = ordered[3 * j + q];
    }
    const auto refined = RefineCrossCorners(minc, approx, options_.edges);
    if (!refined) continue;
    found.push_back({best_id, *refined, best});
  }
  return found;
}

std::vector<DetectedCross> CrossTarget::TrackCrosses(const cv::Mat& image, const PinholeCamera& camera,
                                                     const Eigen::Isometry3d& predicted_room_from_camera) const {
  std::vector<DetectedCross> found;
  if (image.empty() || image.type() != CV_8UC3) return found;
  const Eigen::Isometry3d camera_from_room = predicted_room_from_camera.inverse();
  struct Candidate {
    int id;
    std::array<Eigen::Vector2d, 12> corners;
    Eigen::Vector2d centre;
    Eigen::AlignedBox2d bounds;  // of the projected corners, px
  };
  std::vector<Candidate> candidates;
  const double margin = options_.edges.search_px + 3.0;
  for (const auto& cross : map_.crosses) {
    Candidate c{cross.id, {}, Eigen::Vector2d::Zero(), {}};
    bool inside = true;
    for (int i = 0; i < 12 && inside; ++i) {
      const Eigen::Vector3d p = camera_from_room * silhouettes_[cross.id][i];
      if (p.z() <= 1.0) {
        inside = false;
        break;
      }
      c.corners[i] = camera.project(p);
      const auto& q = c.corners[i];
      inside = q.x() >= margin && q.y() >= margin && q.x() <= image.cols - 1 - margin && q.y() <= image.rows - 1 - margin;
      c.bounds.extend(q);
      c.centre += q / 12.0;
    }
    if (!inside || c.bounds.sizes().maxCoeff() < options_.min_span_px) continue;
    candidates.push_back(c);
  }
  // Spread the crosses used over the view: farthest-point order from the one nearest the image centre.
  const Eigen::Vector2d image_centre(0.5 * image.cols, 0.5 * image.rows);
  std::vector<std::size_t> order;
  if (!candidates.empty()) {
    std::vector<double> nearest(candidates.size(), 1e18);
    std::size_t next = 0;
    for (std::size_t i = 1; i < candidates.size(); ++i)
      if ((candidates[i].centre - image_centre).squaredNorm() < (candidates[next].centre - image_centre).squaredNorm()) next = i;
    while (order.size() < candidates.size()) {
      order.push_back(next);
      nearest[next] = -1;
      std::size_t far = next;
      double far_d = -1;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (nearest[i] < 0) continue;
        nearest[i] = std::min(nearest[i], (candidates[i].centre - candidates[next].centre).squaredNorm());
        if (nearest[i] > far_d) {
          far_d = nearest[i];
          far = i;
        }
      }
      if (far == next) break;
      next = far;
    }
  }
  for (const std::size_t i : order) {
    if (static_cast<int>(found.size()) >= options_.max_tracked_crosses) break;
    const Candidate& c = candidates[i];
    const int pad = static_cast<int>(std::ceil(margin));
    const Eigen::Vector2d lo = c.bounds.min(), size = c.bounds.sizes();
    const cv::Rect roi = cv::Rect(static_cast<int>(lo.x()) - pad, static_cast<int>(lo.y()) - pad,
                                  static_cast<int>(size.x()) + 2 * pad + 2, static_cast<int>(size.y()) + 2 * pad + 2) &
                         cv::Rect(0, 0, image.cols, image.rows);
    std::array<Eigen::Vector2d, 12> local;
    const Eigen::Vector2d offset(roi.x, roi.y);
    for (int k = 0; k < 12; ++k) local[k] = c.corners[k] - offset;
    const auto refined = RefineCrossCorners(image(roi), local, options_.edges);
    if (!refined) continue;
    DetectedCross d;
    d.cross_id = c.id;
    // The predicted pose gives each edge's bow under the lens: its room midpoint's image off the chord.
    std::array<double, 12> sagitta{};
    double area2 = 0;
    for (int e = 0; e < 12; ++e) area2 += c.corners[e].x() * c.corners[(e + 1) % 12].y() - c.corners[(e + 1) % 12].x() * c.corners[e].y();
    const auto& silhouette = silhouettes_[c.id];
    for (int e = 0; e < 12; ++e) {
      const Eigen::Vector2d& a = c.corners[e];
      const Eigen::Vector2d& b = c.corners[(e + 1) % 12];
      const Eigen::Vector2d along = (b - a).normalized();
      const Eigen::Vector2d outward = (area2 > 0 ? 1.0 : -1.0) * Eigen::Vector2d(along.y(), -along.x());
      const Eigen::Vector2d mid = camera.project(camera_from_room * (0.5 * (silhouette[static_cast<size_t>(e)] + silhouette[static_cast<size_t>((e + 1) % 12)])));
      sagitta[static_cast<size_t>(e)] = (mid - 0.5 * (a + b)).dot(outward);
    }
    const auto bow = EdgeBowBias(c.corners, sagitta, options_.edges);
    for (int k = 0; k < 12; ++k) d.corners_px[k] = (*refined)[k] + offset - bow[static_cast<size_t>(k)];
    found.push_back(d);
  }
  return found;
}

std::vector<PlanarCorrespondence> CrossTarget::ToCorrespondences(const std::vector<DetectedCross>& crosses) const {
  std::vector<PlanarCorrespondence> out;
  out.reserve(crosses.size() * 12);
  // Edge e runs from corner e to corner e + 1: arm k's end (3k), its side to the concave corner (3k + 1)
  // and arm k + 1's side from it (3k + 2). Each edge's dilation is its arm colour's.
  static_assert(kDilationClasses == kPaletteSize, "one dilation per palette colour");
  auto arm_of_edge = [](int e) { return e % 3 == 2 ? (e / 3 + 1) % 4 : e / 3; };
  for (const auto& c : crosses) {
    const auto dilation = CornerDilation(c.corners_px);
    const auto& colours = map_.crosses[static_cast<size_t>(c.cross_id)].arm_colours;
    for (int k = 0; k < 12; ++k) {
      PlanarCorrespondence p{silhouettes_[c.cross_id][k], c.corners_px[k], c.cross_id, dilation[static_cast<size_t>(k)], {}};
      p.dilation_class = {colours[static_cast<size_t>(arm_of_edge((k + 11) % 12))], colours[static_cast<size_t>(arm_of_edge(k))]};
      out.push_back(p);
    }
  }
  return out;
}

std::vector<PlanarCorrespondence> CrossTarget::Detect(const cv::Mat& image, const PinholeCamera& camera,
                                                      const Eigen::Isometry3d* predicted_room_from_camera) const {
  return ToCorrespondences(predicted_room_from_camera ? TrackCrosses(image, camera, *predicted_room_from_camera)
                                                      : DetectCrosses(image, camera));
}

}  // namespace st::vision
