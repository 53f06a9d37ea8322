#include "vision/instrument/disc_reading.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vision/colour/palette_match.h"

namespace st::vision::disc {
namespace {
constexpr int kCoverageBins = 36;
}  // namespace

// Two linear passes over a frame's thousands of samples, by histograms; ties at the quarter's threshold
// are taken in scan order.
cv::Vec3d EstimateWhite(const cv::Mat& bgr) {
  std::array<int, 766> by_brightness{};
  int samples = 0;
  for (int v = 0; v < bgr.rows; v += 4) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < bgr.cols; u += 4, ++samples) ++by_brightness[static_cast<size_t>(row[u][0] + row[u][1] + row[u][2])];
  }
  const int top = std::max(1, samples / 4);
  int threshold = 765, above = 0;  // brightness of the quarter's dimmest sample; samples brighter than it
  while (threshold > 0 && above + by_brightness[static_cast<size_t>(threshold)] < top) above += by_brightness[static_cast<size_t>(threshold--)];
  int at_threshold = top - above;
  std::array<std::array<int, 256>, 3> channel{};
  for (int v = 0; v < bgr.rows; v += 4) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < bgr.cols; u += 4) {
      const int b = row[u][0] + row[u][1] + row[u][2];
      if (b < threshold || (b == threshold && at_threshold-- <= 0)) continue;
      for (int k = 0; k < 3; ++k) ++channel[static_cast<size_t>(k)][row[u][k]];
    }
  }
  cv::Vec3d white;
  for (int k = 0; k < 3; ++k) {
    int seen = 0, m = 0;
    while (m < 255 && (seen += channel[static_cast<size_t>(k)][static_cast<size_t>(m)]) <= top / 2) ++m;
    white[k] = std::max(8, m);
  }
  return white;
}

BalancedImage::BalancedImage(const cv::Mat& bgr, const cv::Vec3d& white, const DiscDetectorOptions& options)
    : bgr_(bgr), white_(white),
      gain_{static_cast<float>(1.0 / white[0]), static_cast<float>(1.0 / white[1]), static_cast<float>(1.0 / white[2])},
      min_value_(static_cast<float>(options.min_value)), min_chroma_(static_cast<float>(options.min_chroma)) {}

float BalancedImage::Value(double x, double y) const {
  x = std::clamp(x, 0.0, bgr_.cols - 1.001);
  y = std::clamp(y, 0.0, bgr_.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  return (1 - ay) * ((1 - ax) * value(x0, y0) + ax * value(x0 + 1, y0)) + ay * ((1 - ax) * value(x0, y0 + 1) + ax * value(x0 + 1, y0 + 1));
}

PaletteVoter::PaletteVoter(const cv::Vec3d& white, double max_palette_distance)
    : white_(white), max_d2_(max_palette_distance * max_palette_distance) {
  for (int i = 0; i < kPaletteSize; ++i) {
    const auto& rgb = PaletteAt(i).rgb;
    chroma_[static_cast<size_t>(i)] = WhiteBalancedChromaticity(cv::Vec3d(rgb[2], rgb[1], rgb[0]), cv::Vec3d(255, 255, 255));
  }
}

int PaletteVoter::Vote(const cv::Vec3b& px) const {
  const auto c = WhiteBalancedChromaticity(cv::Vec3d(px[0], px[1], px[2]), white_);
  int best = -1;
  double best_d2 = max_d2_;
  for (int i = 0; i < kPaletteSize; ++i) {
    const auto& p = chroma_[static_cast<size_t>(i)];
    const double d2 = (c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]) + (c[2] - p[2]) * (c[2] - p[2]);
    if (d2 < best_d2) best_d2 = d2, best = i;
  }
  return best;
}

Eigen::Vector2d RayAt(const cv::Mat& rays, double x, double y) {
  x = std::clamp(x, 0.0, rays.cols - 1.001);
  y = std::clamp(y, 0.0, rays.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double ax = x - x0, ay = y - y0;
  auto at = [&](int yy, int xx) {
    const cv::Vec2f r = rays.at<cv::Vec2f>(yy, xx);
    return Eigen::Vector2d(r[0], r[1]);
  };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x0 + 1)) + ay * ((1 - ax) * at(y0 + 1, x0) + ax * at(y0 + 1, x0 + 1));
}

int CodeVotes::Total() const { return std::accumulate(count.begin(), count.end(), 0); }

bool CodeVotes::Decide(int area, const DiscDetectorOptions& o, int* c0, int* c1, bool* two, int* voted) const {
  std::array<int, kPaletteSize> idx;
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return count[static_cast<size_t>(a)] > count[static_cast<size_t>(b)]; });
  const int top = count[static_cast<size_t>(idx[0])], second = count[static_cast<size_t>(idx[1])];
  if (top == 0 || top + second < o.min_vote_share * area) return false;
  *two = second >= o.min_second_colour_share * Total();
  *c0 = *two ? std::min(idx[0], idx[1]) : idx[0];
  *c1 = *two ? std::max(idx[0], idx[1]) : idx[0];
  *voted = top + (*two ? second : 0);
  return true;
}

std::optional<Eigen::Vector2d> RimEdge(const BalancedImage& image, const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                                       double inside_px, const DiscDetectorOptions& o) {
  constexpr double kStep = 0.5;
  constexpr size_t kRimSamples = 8;  // after the fall, where the rim's darkest value is looked for
  std::array<float, 256> prof;
  size_t n = 0, fall = 0;
  float face = 0;
  for (double t = -inside_px; t <= o.max_rim_search_px && n < prof.size(); t += kStep) {
    const Eigen::Vector2d q = p + t * dir;
    if (!image.Inside(q.x(), q.y())) break;
    prof[n++] = image.Value(q.x(), q.y());
    if (n == 2) {
      face = std::max(prof[0], prof[1]);
      if (face < o.min_value) return std::nullopt;
    }
    if (n > 2 && fall == 0 && prof[n - 1] <= 0.5f * face) fall = n - 1;
    if (fall > 0 && n >= fall + kRimSamples) break;
  }
  if (n < 12 || fall == 0 || fall * kStep > 2 * inside_px + 3.0) return std::nullopt;  // no fall near the start
  float rim = prof[fall];
  for (size_t i = fall; i < n; ++i) rim = std::min(rim, prof[i]);
  if (rim > o.rim_dark_ratio * face) return std::nullopt;
  const float level = 0.5f * (face + rim);
  for (size_t i = 1; i < n; ++i) {
    if (prof[i - 1] >= level && prof[i] < level) {
      const double t = -inside_px + kStep * ((i - 1) + (prof[i - 1] - level) / (prof[i - 1] - prof[i]));
      return p + t * dir;
    }
  }
  return std::nullopt;
}

void DiscPlaneBasis(const Eigen::Isometry3d& camera_from_trocar, const Eigen::Vector3d& u_cam, Eigen::Vector3d* e0,
                    Eigen::Vector3d* e1) {
  const Eigen::Vector3d x_cam = camera_from_trocar.linear() * Eigen::Vector3d::UnitX();
  *e0 = (x_cam - x_cam.dot(u_cam) * u_cam).normalized();
  *e1 = u_cam.cross(*e0);
}

std::optional<DiscObservation> GeometryFromFit(const DiscPoseFit& fit, const std::vector<Eigen::Vector2d>& edges_px,
                                               const CatalogInstrument& instrument, const Eigen::Isometry3d& camera_from_trocar,
                                               const PinholeCamera& camera, const DiscDetectorOptions& o) {
  DiscObservation obs;
  obs.present = true;
  obs.instrument = instrument;
  obs.tilt_x_rad = fit.tilt_x_rad;
  obs.tilt_y_rad = fit.tilt_y_rad;
  const Eigen::Vector3d u = Eigen::Vector3d(std::tan(fit.tilt_x_rad), std::tan(fit.tilt_y_rad), 1.0).normalized();
  obs.axis_u_in_trocar = u;
  obs.tilt_deg = std::acos(std::clamp(u.z(), -1.0, 1.0)) * 180.0 / M_PI;
  obs.disc_centre_in_trocar = fit.s_mm * u;
  obs.insertion_mm = instrument.marker_to_tip_mm - fit.s_mm;
  if (obs.insertion_mm < o.min_insertion_mm) return std::nullopt;
  obs.tip_in_trocar = -obs.insertion_mm * u;
  obs.disc_centre_px = camera.project(camera_from_trocar * obs.disc_centre_in_trocar);
  obs.rms_px = fit.rms_px;
  std::array<bool, kCoverageBins> bins{};
  for (size_t i = 0; i < edges_px.size(); ++i) {
    if (!fit.inlier[i]) continue;
    const Eigen::Vector2d d = edges_px[i] - obs.disc_centre_px;
    const int b = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) / (2 * M_PI) * kCoverageBins));
    bins[static_cast<size_t>(std::clamp(b, 0, kCoverageBins - 1))] = true;
  }
  obs.rim_coverage = static_cast<double>(std::count(bins.begin(), bins.end(), true)) / kCoverageBins;
  if (obs.rim_coverage < o.min_rim_coverage) return std::nullopt;
  return obs;
}

double ReadingConfidence(double rim_coverage, double purity, double rms_px, const DiscDetectorOptions& o) {
  return std::clamp(rim_coverage / 0.7, 0.0, 1.0) * std::clamp(purity, 0.0, 1.0) * std::exp(-rms_px / std::max(o.max_rms_px, 1e-6));
}

}  // namespace st::vision::disc
