#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "vision/forceps/instrument_channel.h"

using namespace st::vision;

namespace {

// A blue-grey shaft band across dark red tissue of nearly the same luminance, the colours read off the real
// sequence (data/lap-tool-tracking, frame 1200): shaft BGR (78, 66, 59), tissue (72, 59, 129).
cv::Mat ShaftOnTissue() {
  cv::Mat image(40, 40, CV_8UC3, cv::Scalar(72, 59, 129));
  image(cv::Rect(0, 15, 40, 10)).setTo(cv::Scalar(78, 66, 59));
  return image;
}

double Contrast(const cv::Mat& channel) { return std::abs(double(channel.at<uchar>(5, 20)) - double(channel.at<uchar>(20, 20))); }

}  // namespace

TEST_CASE("the instrument channel separates a grey shaft from red tissue of its luminance", "[vision][forceps]") {
  const cv::Mat image = ShaftOnTissue();
  cv::Mat luminance;
  cv::cvtColor(image, luminance, cv::COLOR_BGR2GRAY);
  const cv::Mat channel = InstrumentChannel(image);
  REQUIRE(channel.type() == CV_8U);
  REQUIRE(channel.size() == image.size());
  // Luminance: 65 against 83. Half redness: the shaft keeps its half luminance, the tissue gains 35.
  CHECK(Contrast(luminance) < 20);
  CHECK(Contrast(channel) >= 2.5 * Contrast(luminance));
  CHECK(channel.at<uchar>(20, 20) < channel.at<uchar>(5, 20));  // the instrument stays the darker side
}

TEST_CASE("the instrument channel at weight 0 is luminance, and grey passes through", "[vision][forceps]") {
  const cv::Mat image = ShaftOnTissue();
  cv::Mat luminance, diff;
  cv::cvtColor(image, luminance, cv::COLOR_BGR2GRAY);
  cv::absdiff(InstrumentChannel(image, InstrumentChannelOptions{0.0}), luminance, diff);
  double worst = 0;
  cv::minMaxLoc(diff, nullptr, &worst);
  CHECK(worst <= 1.0);
  const cv::Mat same = InstrumentChannel(luminance);
  CHECK(same.data == luminance.data);
}

TEST_CASE("the instrument channel rejects what it cannot read", "[vision][forceps]") {
  CHECK_THROWS_AS(InstrumentChannel(cv::Mat()), std::invalid_argument);
  CHECK_THROWS_AS(InstrumentChannel(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0, 0, 0))), std::invalid_argument);
  CHECK_THROWS_AS(InstrumentChannel(ShaftOnTissue(), InstrumentChannelOptions{1.5}), std::invalid_argument);
}
