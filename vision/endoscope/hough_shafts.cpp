#include "vision/endoscope/hough_shafts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace st::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Segment {
  Eigen::Vector2d a, b;
  Eigen::Vector2d dir() const { return (b - a).normalized(); }
  double length() const { return (b - a).norm(); }
};


}  // namespace

std::string HoughShaftOptions::Check() const {
  if (!(blur_sigma_fraction >= 0 && blur_sigma_fraction < 0.05)) return "blur_sigma_fraction must be in [0, 0.05)";
  if (!(edge_fraction > 0 && edge_fraction < 0.5)) return "edge_fraction must be in (0, 0.5)";
  if (!(min_segment_fraction > 0 && min_segment_fraction < 1)) return "min_segment_fraction must be in (0, 1)";
  if (!(max_gap_fraction >= 0)) return "max_gap_fraction must not be negative";
  if (!(votes_fraction > 0)) return "votes_fraction must be positive";
  if (!(max_pair_angle_deg > 0 && max_pair_angle_deg < 45)) return "max_pair_angle_deg must be in (0, 45)";
  if (!(min_separation_fraction > 0 && min_separation_fraction < max_separation_fraction)) {
    return "min_separation_fraction must be positive and below max_separation_fraction";
  }
  if (!(min_overlap >= 0 && min_overlap <= 1)) return "min_overlap must be in [0, 1]";
  if (!(max_endpoint_gap > 0)) return "max_endpoint_gap must be positive";
  if (!(max_prior_distance_fraction > 0)) return "max_prior_distance_fraction must be positive";
  return "";
}

cv::Mat AdaptiveEdges(const cv::Mat& image, const HoughShaftOptions& o) {
  if (image.empty() || image.depth() != CV_8U) throw std::invalid_argument("AdaptiveEdges needs an 8-bit image");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 1) {
    grey = image;
  } else {
    throw std::invalid_argument("AdaptiveEdges needs a grey or BGR image");
  }
  const double sigma = o.blur_sigma_fraction * image.cols;
  cv::Mat blurred = grey;
  if (sigma > 0.3) cv::GaussianBlur(grey, blurred, cv::Size(0, 0), sigma);
  cv::Mat gx, gy;
  cv::Sobel(blurred, gx, CV_16S, 1, 0);
  cv::Sobel(blurred, gy, CV_16S, 0, 1);
  // |gx| + |gy| in 8 bits (saturating): the paper's magnitude, cheap enough for 60 fps stereo.
  cv::Mat ax, ay, mag;
  cv::convertScaleAbs(gx, ax, 0.25);
  cv::convertScaleAbs(gy, ay, 0.25);
  cv::add(ax, ay, mag);
  // The threshold whose edge count is the target: the (1 - edge_fraction) quantile of the magnitude.
  int hist[256] = {0};
  for (int y = 0; y < mag.rows; ++y) {
    const uchar* p = mag.ptr<uchar>(y);
    for (int x = 0; x < mag.cols; ++x) ++hist[p[x]];
  }
  const double target = o.edge_fraction * mag.total();
  double above = 0;
  int threshold = 255;
  while (threshold > 1 && above + hist[threshold] <= target) above += hist[threshold--];
  cv::Mat edges;
  cv::threshold(mag, edges, threshold, 255, cv::THRESH_BINARY);
  return edges;
}

std::vector<EdgeSegment> DetectEdgeSegments(const cv::Mat& image, const HoughShaftOptions& o) {
  if (const std::string err = o.Check(); !err.empty()) throw std::invalid_argument("HoughShaftOptions: " + err);
  const cv::Mat edges = AdaptiveEdges(image, o);
  const double diagonal = std::hypot(image.cols, image.rows);
  std::vector<cv::Vec4i> raw;
  cv::HoughLinesP(edges, raw, 1.0, kPi / 180.0, std::max(10, static_cast<int>(o.votes_fraction * diagonal)),
                  o.min_segment_fraction * diagonal, o.max_gap_fraction * diagonal);
  std::vector<EdgeSegment> segments;
  for (const auto& l : raw) segments.push_back({Eigen::Vector2d(l[0], l[1]), Eigen::Vector2d(l[2], l[3])});
  return segments;
}

std::vector<ShaftPair> DetectShaftPairs(const cv::Mat& image, const HoughShaftOptions& o,
                                        const std::optional<Eigen::Vector2d>& prior_px) {
  return PairSegments(DetectEdgeSegments(image, o), image.size(), o, prior_px);
}

std::vector<ShaftPair> PairSegments(const std::vector<EdgeSegment>& edge_segments, cv::Size size,
                                    const HoughShaftOptions& o, const std::optional<Eigen::Vector2d>& prior_px) {
  if (const std::string err = o.Check(); !err.empty()) throw std::invalid_argument("HoughShaftOptions: " + err);
  struct Image {
    int cols, rows;
  } image{size.width, size.height};
  const double diagonal = std::hypot(image.cols, image.rows);
  std::vector<Segment> segments;
  for (const auto& s : edge_segments) segments.push_back({s.a, s.b});
  const Eigen::Vector2d centre(0.5 * (image.cols - 1), 0.5 * (image.rows - 1));
  const Eigen::Vector2d prior = prior_px.value_or(centre);
  const double cos_max = std::cos(o.max_pair_angle_deg * kPi / 180.0);

  std::vector<ShaftPair> pairs;
  for (size_t i = 0; i < segments.size(); ++i) {
    for (size_t j = i + 1; j < segments.size(); ++j) {
      const Segment& s = segments[i];
      Segment t = segments[j];
      // Parallel.
      const double c = s.dir().dot(t.dir());
      if (std::abs(c) < cos_max) continue;
      if (c < 0) std::swap(t.a, t.b);
      // Separation across, measured from s's line at t's midpoint.
      const Eigen::Vector2d d = s.dir(), n(-d.y(), d.x());
      const double sep = std::abs((0.5 * (t.a + t.b) - s.a).dot(n));
      if (sep < o.min_separation_fraction * image.cols || sep > o.max_separation_fraction * image.cols) continue;
      // Overlap along the shaft.
      const double s0 = 0, s1 = s.length();
      const double t0 = (t.a - s.a).dot(d), t1 = (t.b - s.a).dot(d);
      const double overlap = std::min(s1, t1) - std::max(s0, t0);
      if (overlap < o.min_overlap * std::min(s.length(), t.length())) continue;
      // Tip side: the end whose two endpoints are nearer the prior.
      const double da = (0.5 * (s.a + t.a) - prior).norm(), db = (0.5 * (s.b + t.b) - prior).norm();
      ShaftPair p;
      const bool a_is_tip = da <= db;
      p.tip_end_px = {a_is_tip ? s.a : s.b, a_is_tip ? t.a : t.b};
      p.handle_end_px = {a_is_tip ? s.b : s.a, a_is_tip ? t.b : t.a};
      if ((p.tip_end_px[0] - p.tip_end_px[1]).norm() > o.max_endpoint_gap * sep + sep) continue;
      p.tip_px = 0.5 * (p.tip_end_px[0] + p.tip_end_px[1]);
      if (prior_px && (p.tip_px - *prior_px).norm() > o.max_prior_distance_fraction * diagonal) continue;
      for (int k = 0; k < 2; ++k) {
        const Segment& g = k == 0 ? s : t;
        p.borders[static_cast<size_t>(k)].point_px = 0.5 * (g.a + g.b);
        // Direction from tip towards handle.
        Eigen::Vector2d dir = g.dir();
        if ((p.handle_end_px[static_cast<size_t>(k)] - p.tip_end_px[static_cast<size_t>(k)]).dot(dir) < 0) dir = -dir;
        p.borders[static_cast<size_t>(k)].dir = dir;
      }
      p.length_px = s.length() + t.length();
      p.separation_px = sep;
      pairs.push_back(p);
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const ShaftPair& a, const ShaftPair& b) { return a.length_px > b.length_px; });
  return pairs;
}

}  // namespace st::vision
