// The chamfer distance of the region stage (vision/endoscope/chamfer_distance.h) against OpenCV's
// distanceTransform with the same metric, on random blobs touching the image border.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/chamfer_distance.h"

using st::vision::ChamferDistance;

TEST_CASE("the chamfer distance equals OpenCV's 3x3 L2 distance transform", "[vision][endoscope]") {
  cv::RNG rng(7);
  ChamferDistance chamfer;
  for (int trial = 0; trial < 4; ++trial) {
    cv::Mat mask = cv::Mat::zeros(97 + 13 * trial, 131 - 9 * trial, CV_8U);
    for (int k = 0; k < 12; ++k) {
      cv::ellipse(mask, cv::Point(rng.uniform(-10, mask.cols + 10), rng.uniform(-10, mask.rows + 10)),
                  cv::Size(rng.uniform(3, 40), rng.uniform(3, 25)), rng.uniform(0.0, 180.0), 0, 360, 255, cv::FILLED);
    }
    cv::Mat reference;
    cv::distanceTransform(mask, reference, cv::DIST_L2, 3);
    chamfer.compute(mask);
    double worst = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) worst = std::max(worst, std::abs(chamfer.at(x, y) - reference.at<float>(y, x)));
    }
    CHECK(worst < 1e-3);
    for (const double t : {2.5, 6.0}) {
      cv::Mat ours;
      chamfer.farther_than(t, ours);
      CHECK(cv::countNonZero(ours != (reference > t)) == 0);
    }
  }
  CHECK_THROWS_AS(chamfer.compute(cv::Mat::zeros(4, 4, CV_32F)), std::invalid_argument);
}
