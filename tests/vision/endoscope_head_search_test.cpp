// The head search (vision/endoscope/head_search.h) on a drawn tool: a grey tube ending at x = 200, two
// steel jaws with clipped highlights along them to x = 140, and a clipped highlight of the tissue just
// beyond the jaw tips. The tip must stop at the jaws (less the cap inset), not run over the highlight;
// a rough run cut short by its box is walked on only when the tube continues there.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "vision/endoscope/head_search.h"

using namespace st::vision;

namespace {

cv::Mat DrawnTool() {
  cv::Mat image(300, 400, CV_8UC3, cv::Scalar(120, 110, 220));  // BGR: red tissue
  cv::rectangle(image, cv::Point(200, 135), cv::Point(399, 165), cv::Scalar(60, 60, 60), cv::FILLED);
  for (int side : {-1, 1}) {
    const int y = 150 + side * 6;
    cv::rectangle(image, cv::Point(140, y - 4), cv::Point(200, y + 4), cv::Scalar(170, 170, 170), cv::FILLED);
    cv::line(image, cv::Point(140, y), cv::Point(200, y), cv::Scalar(255, 255, 255), 1);  // the jaw's highlight
  }
  cv::circle(image, cv::Point(127, 150), 10, cv::Scalar(255, 255, 255), cv::FILLED);  // tissue highlight
  return image;
}

ImageLine Axis() {
  ImageLine axis;
  axis.point_px = Eigen::Vector2d(300, 150);
  axis.dir = Eigen::Vector2d(1, 0);  // towards the handle on the right
  return axis;
}

}  // namespace

TEST_CASE("the head search stops at the jaws, not on a highlight of the tissue beyond them", "[vision][endoscope][head]") {
  const cv::Mat image = DrawnTool();
  const HeadSearchOptions options;
  // The rough fit ran over the highlight to x = 118.
  const auto ends = SearchHead(image, 20.0, Axis(), Eigen::Vector2d(205, 150), Eigen::Vector2d(118, 150), false, 31.0, 31.0,
                               cv::Rect(0, 0, 400, 300), options);
  REQUIRE(ends);
  CHECK(ends->distal_px.x() == Approx(140).margin(1.5));
  CHECK(ends->shaft_end_px.x() == Approx(200).margin(2.0));
  CHECK(ends->tip_px.x() == Approx(140 + options.tip_inset_ratio * 31.0).margin(1.5));
  CHECK(ends->head_px.x() == Approx(170).margin(2.0));
  CHECK(std::abs(ends->tip_px.y() - 150) < 1e-9);
}

TEST_CASE("the head search walks on past a box that held only the handle part of the tube", "[vision][endoscope][head]") {
  const cv::Mat image = DrawnTool();
  const HeadSearchOptions options;
  const cv::Rect view(0, 0, 400, 300);
  // The rough run ended at its box, mid-tube: the tube goes on at full width, so does the walk.
  const auto bounded = SearchHead(image, 20.0, Axis(), Eigen::Vector2d(290, 150), Eigen::Vector2d(290, 150), true, 31.0, 31.0,
                                  view, options);
  REQUIRE(bounded);
  CHECK(bounded->distal_px.x() == Approx(140).margin(1.5));
  CHECK(bounded->shaft_end_px.x() == Approx(200).margin(2.0));
  // The same rough end from a run that ended on tissue: the walk stays within a gap of it.
  const auto ended = SearchHead(image, 20.0, Axis(), Eigen::Vector2d(290, 150), Eigen::Vector2d(290, 150), false, 31.0, 31.0,
                                view, options);
  REQUIRE(ended);
  CHECK(ended->distal_px.x() >= 290 - options.max_gap_ratio * 31.0 - 1.0);
}

TEST_CASE("the head search refuses bad options and images", "[vision][endoscope][head]") {
  HeadSearchOptions bad;
  bad.core_ratio = 0;
  CHECK_FALSE(bad.Check().empty());
  const cv::Mat grey(300, 400, CV_8U, cv::Scalar(0));
  CHECK_THROWS_AS(SearchHead(grey, 20.0, Axis(), Eigen::Vector2d(200, 150), Eigen::Vector2d(140, 150), false, 31, 31,
                             cv::Rect(0, 0, 400, 300), HeadSearchOptions{}),
                  std::invalid_argument);
  // A start outside the view is no walk.
  CHECK_FALSE(SearchHead(DrawnTool(), 20.0, Axis(), Eigen::Vector2d(200, 150), Eigen::Vector2d(140, 150), false, 31, 31,
                         cv::Rect(0, 0, 100, 100), HeadSearchOptions{}));
}
