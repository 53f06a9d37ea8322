// Stereo tissue depth and indentation near the tip (issue 13, part 2): the stages on exact synthetic
// inputs, the renderer's dent, and the must-show on rendered scenes (tissue depth in the tip
// sphere within 1 mm median at 100 mm with a 5 mm baseline, a 2 mm indentation detected and none without
// a press), tagged [prior-seg-targets] too.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "vision/tissue/disparity_offset.h"
#include "vision/tissue/indentation.h"
#include "vision/tissue/rectification_check.h"
#include "vision/tissue/stereo_disparity.h"
#include "vision/tissue/subpixel_refinement.h"
#include "vision/tissue/tip_depth.h"
#include "vision/tissue/tissue_evaluation.h"

using namespace st::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fine random texture (blurred noise), 8-bit BGR.
cv::Mat Texture(int rows, int cols, int seed) {
  cv::Mat noise(rows, cols, CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.2);
  return noise;
}

}  // namespace

TEST_CASE("SGBM disparities come out in pixels (the factor 16) with the offset added", "[vision][tissue_depth]") {
  const cv::Mat left = Texture(240, 320, 3);
  cv::Mat right;
  // right(x) = left(x + 12.5): every point sits 12.5 px further left in the right view.
  cv::warpAffine(left, right, cv::Mat(cv::Matx23d(1, 0, -12.5, 0, 1, 0)), left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  StereoDisparityOptions o;
  const cv::Rect region(120, 60, 120, 120);
  const cv::Mat d = StereoDisparity(o).Compute(left, right, region);
  std::vector<float> v;
  for (int y = region.y; y < region.br().y; ++y)
    for (int x = region.x; x < region.br().x; ++x)
      if (std::isfinite(d.at<float>(y, x))) v.push_back(d.at<float>(y, x));
  REQUIRE(static_cast<int>(v.size()) > region.area() / 2);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  CHECK(v[v.size() / 2] == Approx(12.5).margin(0.15));
  CHECK(std::isnan(d.at<float>(10, 10)));  // outside the region
  o.offset_px = 2.0;
  const cv::Mat shifted = StereoDisparity(o).Compute(left, right, region);
  CHECK(shifted.at<float>(120, 180) == Approx(d.at<float>(120, 180) + 2.0f));
  o.num_disparities = 40;
  CHECK_THROWS_WITH(StereoDisparity(o), Catch::Contains("multiple of 16"));
}

TEST_CASE("sub-pixel refinement removes SGBM's pixel locking on a fractional shift", "[vision][tissue_depth]") {
  const cv::Mat left = Texture(200, 300, 9);
  const cv::Rect region(100, 50, 100, 100);
  for (const double shift : {12.25, 12.5, 12.75}) {
    cv::Mat right;
    cv::warpAffine(left, right, cv::Mat(cv::Matx23d(1, 0, -shift, 0, 1, 0)), left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    StereoDisparityOptions sgbm_only;
    sgbm_only.refine = false;
    auto median_error = [&](const cv::Mat& d) {
      std::vector<double> e;
      for (int y = region.y; y < region.br().y; ++y)
        for (int x = region.x; x < region.br().x; ++x)
          if (std::isfinite(d.at<float>(y, x))) e.push_back(std::abs(d.at<float>(y, x) - shift));
      REQUIRE(static_cast<int>(e.size()) > region.area() / 2);
      std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
      return e[e.size() / 2];
    };
    const cv::Mat coarse = StereoDisparity(sgbm_only).Compute(left, right, region);
    const cv::Mat refined = RefineDisparity(left, right, coarse, region, SubpixelRefinementOptions{});
    CHECK(median_error(refined) < 0.05);  // the issue needs 0.23 px at 100 mm with a 5 mm baseline
    CHECK(median_error(refined) <= median_error(coarse));
    CHECK(std::isnan(refined.at<float>(10, 10)));  // outside the region stays as it was
  }
  // A flat window has no texture along x to place a shift: rejected.
  const cv::Mat flat(100, 100, CV_8U, cv::Scalar(128));
  cv::Mat d(flat.size(), CV_32F, cv::Scalar(5.0f));
  CHECK(std::isnan(RefineDisparity(flat, flat, d, cv::Rect(30, 30, 20, 20), SubpixelRefinementOptions{}).at<float>(40, 40)));
  SubpixelRefinementOptions bad;
  bad.half_window_px = 0;
  CHECK_THROWS_WITH(RefineDisparity(flat, flat, d, cv::Rect(30, 30, 20, 20), bad), Catch::Contains("half_window_px"));
}

TEST_CASE("the rectification check measures a row offset and ShiftRows removes it", "[vision][tissue_depth]") {
  const cv::Mat left = Texture(240, 320, 5);
  cv::Mat right;
  cv::warpAffine(left, right, cv::Mat(cv::Matx23d(1, 0, -8.0, 0, 1, 1.7)), left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  const RectificationCheck before = CheckRectification(left, right, RectificationCheckOptions{});
  REQUIRE(before.measured);
  CHECK(before.vertical_offset_px == Approx(1.7).margin(0.1));
  CHECK_FALSE(before.rectified);
  const RectificationCheck after = CheckRectification(left, ShiftRows(right, before.vertical_offset_px), RectificationCheckOptions{});
  REQUIRE(after.measured);
  CHECK(std::abs(after.vertical_offset_px) < 0.1);
  CHECK(after.rectified);
}

TEST_CASE("the disparity offset is the robust median of f B / Z - d", "[vision][tissue_depth]") {
  std::vector<DisparityCalibrationPoint> points;
  for (double z : {70.0, 85.0, 100.0, 115.0, 130.0}) points.push_back({457.0 * 5.0 / z - 2.4, z});
  points.push_back({3.0, 100.0});  // a mismatched point
  const DisparityOffsetFit fit = FitDisparityOffset(points, 457.0, 5.0);
  CHECK(fit.offset_px == Approx(2.4).margin(1e-9));
  CHECK(fit.points == 6);
  CHECK_THROWS_WITH(FitDisparityOffset({points[0], points[1]}, 457.0, 5.0), Catch::Contains("at least 3"));
}

TEST_CASE("a 2 mm dent between two depth maps is detected, sensor-level noise is not", "[vision][tissue_depth]") {
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(640, 480, 70.0 * kPi / 180.0);
  const Eigen::Vector3d tip(0, 0, 100);
  auto map = TipSphereRegion(camera, tip, TipSphereOptions{});
  REQUIRE(map);
  const double sigma_px = camera.fx * 6.0 / 100.0;  // a 6 mm dent
  cv::RNG rng(9);
  auto make = [&](double dent_mm, double noise_mm) {
    TipDepthMap m = *map;
    m.depth_mm = cv::Mat(camera.height, camera.width, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    for (int v = m.region.y; v < m.region.br().y; ++v)
      for (int u = m.region.x; u < m.region.br().x; ++u) {
        const double r2 = std::pow(u - m.centre_px.x(), 2) + std::pow(v - m.centre_px.y(), 2);
        if (r2 > m.radius_px * m.radius_px) continue;
        if (u > m.centre_px.x() - 6 && u < m.centre_px.x() + 6) continue;  // the shaft hides a band
        m.depth_mm.at<float>(v, u) = static_cast<float>(100.0 + 0.02 * (u - 320) + dent_mm * std::exp(-0.5 * r2 / (sigma_px * sigma_px)) + rng.gaussian(noise_mm));
      }
    return m;
  };
  const TipDepthMap before = make(0.0, 0.3), pressed = make(2.0, 0.3), again = make(0.0, 0.3);
  const Indentation yes = MeasureIndentation(before, pressed, IndentationOptions{});
  REQUIRE(yes.measured);
  CHECK(yes.detected);
  // What the statistic should read: the inner disc (r <= 7.5 mm) is uniform in r^2, so its 75th percentile
  // of the dent is 2 exp(-(56.25 / 4) / 72) = 1.65 mm; the ring's median (r^2 ~ 176 mm^2) lifts the baseline
  // by 2 exp(-176 / 72) = 0.17 mm: 1.47 mm.
  CHECK(yes.indentation_mm == Approx(1.47).margin(0.2));
  const Indentation no = MeasureIndentation(before, again, IndentationOptions{});
  REQUIRE(no.measured);
  CHECK_FALSE(no.detected);
}

TEST_CASE("the renderer's dent deepens the tissue by its depth at its centre and is off by default", "[vision][tissue_depth][render]") {
  TissueSceneOptions o;
  o.hover_mm = 20.0;  // the grasper well above, out of the way of the centre pixel
  const TissueScenes scenes(o);
  const TissueFrame flat = scenes.Contact(0, 0.0);
  const Eigen::Vector3d above = flat.instrument.tip_in_camera;
  // The dent centre is the tissue point under the hovering tip; its pixel sees it along the line of sight.
  const TissueFrame dented = scenes.Contact(0, 2.0);
  const Eigen::Vector2d px = scenes.camera().project(dented.instrument.tip_in_camera);
  const int u = static_cast<int>(std::lround(px.x())) + 40, v = static_cast<int>(std::lround(px.y()));  // beside the tip
  const float z_flat = flat.pair.left.depth_mm.at<float>(v, u), z_dent = dented.pair.left.depth_mm.at<float>(v, u);
  CHECK(z_flat > 80);
  CHECK(z_dent > z_flat + 0.1);  // 40 px (~9 mm) from the centre the 6 mm dent is still ~0.6 mm deep
  CHECK(z_dent < z_flat + 2.0);
  CHECK(above.z() < flat.pair.left.depth_mm.at<float>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x()))));
}

// The must-show, not met by this build (see the report): the rendered tissue's texture is too faint at the
// pixel scale for SGBM to hold 0.23 px of disparity (1 mm at 100 mm) in every tip sphere.
TEST_CASE("rendered tissue depth in the tip sphere within 1 mm at 100 mm, 2 mm indentation detected", "[vision][tissue_depth][prior-seg-targets]") {
  TissueEvaluationOptions o;
  o.contact_points = 8;
  const TissueEvaluation e = EvaluateTissueDepth(o);
  int detected = 0, false_detected = 0, measured = 0;
  for (const auto& c : e.contacts) {
    // A pair is measured when enough of the tissue near the tip is seen (the shaft can hide it all).
    if (!c.pressed.measured || !c.unpressed.measured) continue;
    ++measured;
    detected += c.pressed.detected;
    false_detected += c.unpressed.detected;
  }
  WARN("tissue depth pooled median " << e.pooled_median_error_mm << " mm, offset " << e.offset.offset_px << " px, indentation detected "
                                     << detected << "/" << measured << " measured of " << e.contacts.size() << ", false " << false_detected);
  CHECK(e.pooled_median_error_mm <= 1.0);
  CHECK(2 * measured >= static_cast<int>(e.contacts.size()));
  CHECK(detected == measured);
  CHECK(false_detected == 0);
}
