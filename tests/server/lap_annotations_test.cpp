// The laparoscopic annotation XML (server/io/lap_annotations.h), the lap-tracking score, and the
// monocular tracker on the real annotated sequence of ../shared/data/lap-tool-tracking.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "server/io/lap_annotations.h"
#include "tests/support.h"

using namespace st::server;

TEST_CASE("the annotation XML gives every tool of every frame", "[server][lap]") {
  const std::string xml =
      "<?xml version='1.0'?><tagDocument><numberOfFrames>2</numberOfFrames>"
      "<frame><PositionIndex> 1175 </PositionIndex><tool> 122 245 67.5 5.85 </tool></frame>"
      "<frame><PositionIndex> 1194 </PositionIndex><tool> 150 221 65.1 5.86 </tool><tool> 110 96 55.4 4.36 </tool></frame>"
      "</tagDocument>";
  const LapAnnotations a = ParseLapAnnotations(xml, "test.xml");
  REQUIRE(a.size() == 2);
  REQUIRE(a.at(1175).size() == 1);
  CHECK(a.at(1175)[0].row == 122);
  CHECK(a.at(1175)[0].col == 245);
  CHECK(a.at(1175)[0].angle_rad == Approx(5.85));
  REQUIRE(a.at(1194).size() == 2);
  CHECK(a.at(1194)[1].col == 96);
}

TEST_CASE("a malformed annotation XML is refused with the frame named", "[server][lap]") {
  CHECK_THROWS_WITH(ParseLapAnnotations("<frame><PositionIndex> 7 </PositionIndex><tool> 1 2 3 </tool></frame>", "a.xml"),
                    Catch::Contains("frame 7") && Catch::Contains("four numbers"));
  CHECK_THROWS_WITH(ParseLapAnnotations("<frame><tool> 1 2 3 4 </tool></frame>", "a.xml"), Catch::Contains("PositionIndex"));
  CHECK_THROWS_WITH(ParseLapAnnotations("<frame><PositionIndex> 7 </PositionIndex>", "a.xml"), Catch::Contains("not closed"));
  CHECK_THROWS_WITH(ParseLapAnnotations("<tagDocument></tagDocument>", "a.xml"), Catch::Contains("no <frame>"));
  CHECK_THROWS_WITH(ParseLapAnnotations("<frame><PositionIndex>1</PositionIndex></frame><frame><PositionIndex>1</PositionIndex></frame>", "a.xml"),
                    Catch::Contains("twice"));
  CHECK_THROWS_AS(ReadLapAnnotations("/nonexistent/train.xml"), std::invalid_argument);
}

TEST_CASE("the lap-tracking score matches each annotation to the nearest head and counts misses", "[server][lap]") {
  LapAnnotations truth;
  truth[1] = {{100, 100, 50, 0.0}, {50, 200, 50, 1.5707963}};  // row, col, scale, angle
  truth[2] = {{10, 10, 50, 0.0}};
  truth[9] = {{0, 0, 50, 0.0}};  // not among the frames present: not counted
  std::map<long long, std::vector<LapEstimate>> estimates;
  estimates[1] = {{105, 100, -1, 0.02}, {200, 62, 0, 1}};  // 5 px with a near-opposite direction; 12 px
  estimates[2] = {};                                       // a miss
  estimates[3] = {{1, 1, 1, 0}};                           // no annotation: frames only
  const LapScore s = ScoreLapTracking(truth, estimates, {10, 20});
  CHECK(s.frames == 3);
  CHECK(s.annotations == 3);
  CHECK(s.matched == 2);
  CHECK(s.within_px[0].second == Approx(1.0 / 3));
  CHECK(s.within_px[1].second == Approx(2.0 / 3));
  CHECK(s.mean_px == Approx(8.5));
  CHECK(s.median_px == Approx(12.0));
  CHECK(s.angle_median_deg < 1.2);  // directions modulo 180 degrees
  CHECK(std::isinf(s.errors_px[2]));
}

// The targets on the real sequence: 85 % within 20 px, 95 % within 40 px, angle median 3 deg.
// This build (see the report of issue 6): 85.6 %, 95.7 %, 2.54 deg.
TEST_CASE("the Frangi tracker on the real laparoscopic sequence meets the issue's targets", "[server][lap][data]") {
  const auto dir = st::testing::shared_data() / "lap-tool-tracking";
  ST_SKIP_WITHOUT(dir / "train.xml");
  const LapEvaluation e = EvaluateLapSequence(dir, {20, 40});
  CHECK(e.score.frames == 150);
  CHECK(e.score.annotations == 257);
  CHECK(e.score.within_px[0].second >= 0.85);
  CHECK(e.score.within_px[1].second >= 0.95);
  CHECK(e.score.angle_median_deg <= 3.0);
}
