#include <catch2/catch.hpp>

#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support.h"
#include "vision/forceps/burnt_in_text.h"
#include "vision/forceps/forceps_scenes.h"
#include "vision/forceps/part_candidates.h"

using namespace st::vision;

namespace {

// The share of `box` that the found lines cover.
double Covered(const cv::Rect& box, const std::vector<cv::Rect>& found) {
  cv::Mat m(box.size(), CV_8U, cv::Scalar(0));
  for (const cv::Rect& r : found)
    if (const cv::Rect overlap = r & box; !overlap.empty()) m(overlap - box.tl()).setTo(255);
  return cv::countNonZero(m) / static_cast<double>(box.area());
}

}  // namespace

TEST_CASE("no burnt-in text is found on rendered laparoscope frames", "[vision][forceps]") {
  // Wet highlights, polished jaws and shafts of every randomised look: none is a line of letters.
  const PinholeCamera camera = ForcepsCamera();
  std::mt19937_64 rng(21);
  for (int f = 0; f < 16; ++f) {
    const LaparoscopeRenderer renderer(camera, ForcepsTissue(static_cast<std::uint64_t>(30 + f)));
    const LaparoscopeFrameSpec spec = f % 2 ? RandomForcepsFrame(rng, camera) : RandomForcepsFrame(rng, camera, 30.0, 0.0, InstrumentRandomisation{});
    CHECK(FindBurntInText(renderer.Render(spec).image).empty());
  }
}

TEST_CASE("a caption drawn into a frame is found and left out of the part search", "[vision][forceps]") {
  const PinholeCamera camera = ForcepsCamera();
  const LaparoscopeRenderer renderer(camera, ForcepsTissue(3));
  std::mt19937_64 rng(5);
  cv::Mat image = renderer.Render(RandomForcepsFrame(rng, camera)).image;
  // Two lines of a subtitle, glyphs ~4 % of the height as the real sequence's.
  const std::vector<std::pair<std::string, cv::Point>> lines = {{"Calot triangle is dissected", {110, 330}},
                                                                {"to expose the cystic duct", {130, 380}}};
  std::vector<cv::Rect> boxes;
  for (const auto& [text, origin] : lines) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.8, 2, &baseline);
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(245, 245, 245), 2, cv::LINE_AA);
    boxes.push_back(cv::Rect(origin.x, origin.y - size.height, size.width, size.height + baseline));
  }
  const auto found = FindBurntInText(image);
  REQUIRE(found.size() >= 2);
  for (const cv::Rect& box : boxes) CHECK(Covered(box, found) >= 0.9);
  // Nothing far from the caption: every found box overlaps a line's box.
  for (const cv::Rect& r : found) CHECK(std::any_of(boxes.begin(), boxes.end(), [&](const cv::Rect& b) { return (r & b).area() > 0; }));

  const HogField field(cv::Mat(image.rows, image.cols, CV_8U, cv::Scalar(0)), cv::Rect(0, 0, image.cols, image.rows));
  ColourGateOptions gate_options;
  gate_options.max_red_minus_green = 0;  // the text guard alone
  const cv::Mat gate = InstrumentColourGate(image, field, gate_options);
  const cv::Point inside(boxes[0].x + boxes[0].width / 2, boxes[0].y + boxes[0].height / 2);
  CHECK(gate.at<uchar>(inside.y / HogField::kGrid - field.j0(), inside.x / HogField::kGrid - field.i0()) == 0);
  CHECK(gate.at<uchar>(20, 20) == 255);
  gate_options.burnt_in_text.enabled = false;
  CHECK(static_cast<size_t>(cv::countNonZero(InstrumentColourGate(image, field, gate_options))) == gate.total());
}

TEST_CASE("the real sequence's subtitle is found, its frames without one stay clear", "[vision][forceps][data]") {
  const auto frames = st::testing::shared_data() / "lap-tool-tracking" / "frames";
  ST_SKIP_WITHOUT(frames);
  // Frame 1200 has no caption (white specks of a wet liver at its lower left); 1280 has three lines over
  // the lower half.
  CHECK(FindBurntInText(cv::imread((frames / "001200.png").string())).empty());
  const cv::Mat captioned = cv::imread((frames / "001280.png").string());
  const auto found = FindBurntInText(captioned);
  CHECK(found.size() >= 3);
  for (const cv::Rect& r : found) {
    CHECK(r.y > captioned.rows / 2);
    CHECK(r.width > captioned.cols / 4);
  }
}

TEST_CASE("burnt-in text options and input are checked", "[vision][forceps]") {
  BurntInTextOptions bad;
  bad.min_glyph_height_share = 0.2;  // above the largest
  CHECK_FALSE(bad.Check().empty());
  CHECK_THROWS_AS(FindBurntInText(cv::Mat(10, 10, CV_8UC3), bad), std::invalid_argument);
  CHECK_THROWS_AS(FindBurntInText(cv::Mat(10, 10, CV_8U)), std::invalid_argument);
  CHECK(BurntInTextOptions{}.Check().empty());
}
