// The stereo tip tracker's stages on drawn scenes with exact geometry: a horizontal black shaft ending at
// x = 400 with two steel jaws beyond it whose rounded ends are centred at x = 355, over pink textured
// tissue with a white highlight just past the jaws. Draw can also make a right view (the instrument at a
// disparity varying along the shaft, the tissue at another).
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/stereo_head_end.h"
#include "vision/endoscope/stereo_pair_check.h"
#include "vision/endoscope/stereo_tip_disparity.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTipX = 355.0, kShaftEndX = 400.0, kRow = 240.0, kHalfWidth = 10.0, kJawRadius = 4.5;

double SegmentDistance(double x, double y, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double t = std::clamp(((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(x - x0 - t * dx, y - y0 - t * dy);
}

Eigen::Vector3d Tissue(double u, double y, bool highlight) {
  if (highlight && std::hypot(u - 335.0, y - kRow) < 7.0) return Eigen::Vector3d(252, 252, 255);  // a wet highlight
  const double t = 20.0 * std::sin(0.21 * u) * std::cos(0.17 * y) + 12.0 * std::sin(0.05 * u + 0.11 * y);
  return Eigen::Vector3d(130 + 0.3 * t, 115 + 0.5 * t, 225 + 0.2 * t);
}

// BGR of the instrument at (x, y) of the left view, nullopt off it.
std::optional<Eigen::Vector3d> Instrument(double x, double y) {
  if (x >= kShaftEndX && std::abs(y - kRow) <= kHalfWidth) {
    const double stripe = std::abs(y - (kRow - 3.0)) < 1.5 ? 160.0 : 0.0;  // the highlight along the shaft
    return Eigen::Vector3d::Constant(35.0 + stripe);
  }
  for (double side : {-1.0, 1.0}) {
    if (SegmentDistance(x, y, kShaftEndX, kRow + side * 2.0, kTipX, kRow + side * 5.0) <= kJawRadius) {
      return Eigen::Vector3d::Constant(165.0);
    }
  }
  return std::nullopt;
}

// 3 x 3 supersampled; right: the instrument at disparity d0 + g (x - kTipX), the tissue at tissue_d.
// highlight: the wet highlight past the jaws (in the right view it may abut the jaws' end, whose edge
// then differs from the left one's: the match is biased by up to a pixel there, see MatchTipDepth).
cv::Mat Draw(bool right, double d0, double g, double tissue_d, unsigned seed, bool highlight = true) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  cv::Mat image(480, 640, CV_32FC3);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int sy = -1; sy <= 1; ++sy) {
        for (int sx = -1; sx <= 1; ++sx) {
          const double xr = x + sx / 3.0, yr = y + sy / 3.0;
          // Left x seen at right xr: xr = xl - (d0 + g (xl - kTipX)).
          const double xl = right ? (xr + d0 - g * kTipX) / (1.0 - g) : xr;
          const auto c = Instrument(xl, yr);
          sum += c ? *c : Tissue(right ? xr + tissue_d : xr, yr, highlight);
        }
      }
      sum /= 9.0;
      for (int k = 0; k < 3; ++k) image.at<cv::Vec3f>(y, x)[k] = static_cast<float>(sum[k]);
    }
  }
  // The optics' blur (as the renderer's 0.7 px), then sensor noise.
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.7);
  cv::Mat out(image.size(), CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      for (int k = 0; k < 3; ++k) out.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uchar>(image.at<cv::Vec3f>(y, x)[k] + noise(rng));
    }
  }
  return out;
}

InstrumentTrack Shaft() {
  InstrumentTrack t;
  t.tip_px = Eigen::Vector2d(kShaftEndX, kRow);
  t.axis.point_px = t.tip_px;
  t.axis.dir = Eigen::Vector2d::UnitX();
  t.borders[0].point_px = Eigen::Vector2d(500, kRow - kHalfWidth);
  t.borders[1].point_px = Eigen::Vector2d(500, kRow + kHalfWidth);
  t.borders[0].dir = t.borders[1].dir = Eigen::Vector2d::UnitX();
  return t;
}

}  // namespace

TEST_CASE("the head's end is found past the shaft, not at a highlight beyond it", "[vision][endoscope][stereo]") {
  const cv::Mat left = Draw(false, 0, 0, 0, 1);
  const auto head = FindHeadEnd(left, Shaft(), HeadEndOptions{});
  REQUIRE(head);
  CHECK(std::abs(head->tip_px.x() - kTipX) <= 1.0);
  CHECK(std::abs(head->tip_px.y() - kRow) <= 0.01);
}

TEST_CASE("the tip's depth comes from matching the head along the epipolar line", "[vision][endoscope][stereo]") {
  StereoCamera stereo;
  stereo.left = stereo.right = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  stereo.right_from_left.translation() = Eigen::Vector3d(-5.0, 0, 0);
  const double fb = stereo.left.fx * 5.0;
  {  // the right view the left one moved by 23 px
    const cv::Mat left = Draw(false, 0, 0, 0, 2, false);
    cv::Mat right;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -23.0, 0, 1, 0);
    cv::warpAffine(left, right, shift, left.size());
    const auto head = FindHeadEnd(left, Shaft(), HeadEndOptions{});
    REQUIRE(head);
    const auto depth = MatchTipDepth(stereo, left, right, Shaft(), *head, TipDisparityOptions{});
    REQUIRE(depth);
    CHECK(std::abs(head->tip_px.x() - depth->right_tip_px.x() - 23.0) <= 0.05);
  }
  for (const double g : {0.0, 0.02}) {  // the shaft parallel to the image, or nearer towards the handle
    const double d0 = 23.3;
    // No highlight: one abutting the jaws' end in the right view only biases the match (0.4-0.9 px here).
    const cv::Mat left = Draw(false, 0, 0, 0, 2, false), right = Draw(true, d0, g, 13.0, 3, false);
    const auto head = FindHeadEnd(left, Shaft(), HeadEndOptions{});
    REQUIRE(head);
    const auto depth = MatchTipDepth(stereo, left, right, Shaft(), *head, TipDisparityOptions{});
    REQUIRE(depth);
    // The disparity the instrument has at the found tip.
    const double truth = d0 + g * (head->tip_px.x() - kTipX);
    CHECK(std::abs(head->tip_px.x() - depth->right_tip_px.x() - truth) <= 0.15);
    CHECK(std::abs(depth->depth_mm - fb / truth) <= 0.15 / truth * depth->depth_mm);
  }
}

TEST_CASE("a shaft border paired with the highlight stripe does not bound a shaft", "[vision][endoscope][stereo]") {
  const cv::Mat left = Draw(false, 0, 0, 0, 4);
  auto pair_of = [](double y0, double y1) {
    ShaftPair p;
    for (int k = 0; k < 2; ++k) {
      const double y = k == 0 ? y0 : y1;
      p.borders[static_cast<size_t>(k)].point_px = Eigen::Vector2d(520, y);
      p.borders[static_cast<size_t>(k)].dir = Eigen::Vector2d::UnitX();
      p.tip_end_px[static_cast<size_t>(k)] = Eigen::Vector2d(kShaftEndX + 2, y);
      p.handle_end_px[static_cast<size_t>(k)] = Eigen::Vector2d(639, y);
    }
    p.separation_px = std::abs(y1 - y0);
    return p;
  };
  const ShaftPairCheckOptions options;
  CHECK(PairBoundsShaft(left, pair_of(kRow - kHalfWidth, kRow + kHalfWidth), options));
  CHECK_FALSE(PairBoundsShaft(left, pair_of(kRow - 4.5, kRow + kHalfWidth), options));
  CHECK_FALSE(PairBoundsShaft(left, pair_of(kRow - kHalfWidth, kRow - 4.5), options));
}
