#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>

#include "tests/support.h"
#include "vision/poster/palette.h"
#include "vision/poster/poster_design.h"
#include "vision/poster/poster_identifiability.h"
#include "vision/poster/poster_map.h"

using namespace st::vision;

TEST_CASE("code book: every ordered colour triple once, so three arms name a cross", "[vision][poster]") {
  const auto& book = CrossCodeBook();
  REQUIRE(book.size() == 30);
  std::set<std::array<int, 3>> triples;
  for (const auto& code : book) {
    std::set<int> colours(code.begin(), code.end());
    REQUIRE(colours.size() == 4);
    for (int r = 0; r < 4; ++r) {
      const auto c = RotateCode(code, r);
      triples.insert({c[0], c[1], c[2]});
    }
  }
  CHECK(triples.size() == 120);  // 6 * 5 * 4: each triple exactly once
  for (size_t a = 0; a < book.size(); ++a)
    for (size_t b = a + 1; b < book.size(); ++b) CHECK(CyclicCodeDistance(book[a], book[b]) >= 2);
}

TEST_CASE("default 1500x1200 poster: no two pairs of crosses share code and geometry", "[vision][poster]") {
  const PosterMap map = DesignPoster(PosterDesignOptions{});
  REQUIRE(map.Check().empty());
  CHECK(map.crosses.size() == 30);
  std::set<CrossCode> codes;
  for (const auto& c : map.crosses) codes.insert(c.arm_colours);
  CHECK(codes.size() == map.crosses.size());
  // All ordered pairs, counting single-arm misreads as the same code.
  CHECK(FindConfusablePairs(map).empty());
  // Two crosses always give a non-degenerate planar target: their 34 points span the plane.
  for (size_t i = 0; i < map.crosses.size(); ++i)
    for (size_t j = i + 1; j < map.crosses.size(); ++j)
      CHECK((map.crosses[i].centre_mm - map.crosses[j].centre_mm).norm() > map.crosses[i].size_mm);
}

TEST_CASE("a large poster reuses codes and still keeps every pair unique", "[vision][poster]") {
  PosterDesignOptions options;
  options.area_width_mm = 3000;
  options.area_height_mm = 2400;
  options.px_per_mm = 1;
  const PosterMap map = DesignPoster(options);
  REQUIRE(map.crosses.size() > CrossCodeBook().size());
  CHECK(FindConfusablePairs(map).empty());
}

TEST_CASE("the identifiability check catches a poster with repeated codes on a grid", "[vision][poster]") {
  PosterMap map = DesignPoster(PosterDesignOptions{});
  for (auto& c : map.crosses) c.arm_colours = CrossCodeBook()[static_cast<size_t>(c.id % 3)];  // period-3 codes
  CHECK_FALSE(FindConfusablePairs(map).empty());
  // A single misread arm is a confusion too: cross 1 gets a code one arm away from cross 0's.
  PosterMap near = DesignPoster(PosterDesignOptions{});
  near.crosses[1].arm_colours = near.crosses[0].arm_colours;
  near.crosses[1].arm_colours[3] = (near.crosses[1].arm_colours[3] + 1) % kPaletteSize;
  IdentifiabilityOptions strict;
  CHECK_FALSE(FindConfusablePairs(near, strict).empty());
}

TEST_CASE("poster map round-trips through JSON and names bad fields", "[vision][poster]") {
  PosterDesignOptions options;
  options.px_per_mm = 2;
  const PosterMap map = DesignPoster(options);
  const PosterMap back = PosterMapFromJson(PosterMapToJson(map));
  REQUIRE(back.crosses.size() == map.crosses.size());
  CHECK(back.mm_per_px == Approx(map.mm_per_px));
  CHECK(back.png_top_left_mm.isApprox(map.png_top_left_mm));
  for (size_t i = 0; i < map.crosses.size(); ++i) {
    CHECK(back.crosses[i].arm_colours == map.crosses[i].arm_colours);
    CHECK((back.crosses[i].features[3].p_in_room - map.crosses[i].features[3].p_in_room).norm() < 1e-9);
  }
  CHECK_THROWS_WITH(PosterMapFromJson("{\"units\": \"mm\"}"), Catch::Contains("png"));
  CHECK_THROWS_WITH(PosterMapFromJson("not json"), Catch::Contains("not valid JSON"));
  std::string text = PosterMapToJson(map);
  text.replace(text.find("\"red\""), 5, "\"pink\"");
  CHECK_THROWS_WITH(PosterMapFromJson(text), Catch::Contains("colours"));
  CHECK_THROWS_WITH(LoadPosterMap("/nonexistent/poster.json"), Catch::Contains("/nonexistent/poster.json"));
}

TEST_CASE("poster art puts each region where the map says", "[vision][poster]") {
  PosterDesignOptions options;
  options.px_per_mm = 2;
  const PosterMap map = DesignPoster(options);
  const cv::Mat art = RenderPosterArt(map);
  REQUIRE(art.cols == 3000);
  REQUIRE(art.rows == 2400);
  for (const auto& c : map.crosses) {
    const double a = 0.5 * c.size_mm, w = 0.5 * c.arm_width_mm;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d d(std::cos(k * M_PI_2), std::sin(k * M_PI_2));
      const Eigen::Vector2d px = map.RoomToPixel(c.centre_mm + 0.5 * (w + a - c.outline_mm) * d);
      const cv::Vec3b got = art.at<cv::Vec3b>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
      CHECK(got == PaletteBgr(c.arm_colours[static_cast<size_t>(k)]));
    }
    // Just outside an arm end is white, just inside is the outline.
    const Eigen::Vector2d end = c.features[1].p_in_room.head<2>();
    const Eigen::Vector2d out = map.RoomToPixel(end + Eigen::Vector2d(1.5, 0)), in = map.RoomToPixel(end - Eigen::Vector2d(1.5, 0));
    CHECK(art.at<cv::Vec3b>(static_cast<int>(out.y()), static_cast<int>(out.x()))[1] == 255);
    CHECK(art.at<cv::Vec3b>(static_cast<int>(in.y()), static_cast<int>(in.x()))[1] == kOutlineRgb[1]);
  }
  const std::string svg = PosterSvg(map);
  CHECK(svg.find("width=\"1500.000mm\"") != std::string::npos);
  CHECK(svg.find("<g id=\"cross29\">") != std::string::npos);
}
