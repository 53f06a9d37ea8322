// Phase tables (Cholec80 CSV), ANVIL files (POEM) and the folders that hold them.
#include <catch2/catch.hpp>

#include <fstream>

#include "server/io/anvil.h"
#include "server/io/phase_table.h"
#include "support.h"

namespace fs = std::filesystem;
using st::server::ParseFrameTimestamp;

namespace {
fs::path TempFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "st_phase_table_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("HH:MM:SS:FF timestamps are read at 25 fps, NA is absent, bad ones are refused", "[phase][io]") {
  CHECK(*ParseFrameTimestamp("01:02:03:05", 25, "x") == Approx(3723.2));
  CHECK(!ParseFrameTimestamp("NA", 25, "x"));
  CHECK(!ParseFrameTimestamp("", 25, "x"));
  CHECK_THROWS_WITH(ParseFrameTimestamp("00:00:01:25", 25, "video01 Prep-S"), Catch::Contains("video01 Prep-S"));
  CHECK_THROWS_AS(ParseFrameTimestamp("00:61:00:00", 25, "x"), std::invalid_argument);
  CHECK_THROWS_AS(ParseFrameTimestamp("12:30", 25, "x"), std::invalid_argument);
  CHECK_THROWS_AS(ParseFrameTimestamp("aa:00:00:00", 25, "x"), std::invalid_argument);
}

TEST_CASE("a phase table with padded names, NA phases and extra columns is read", "[phase][io]") {
  const auto p = TempFile("table.csv",
                          "ID,Prep-S,Prep-E,Prep-T,Calot dissection  -S,Calot dissection  -E,Calot dissection  -T,"
                          "Clip-S,Clip-E,Clip-T,full\n"
                          "video01,00:00:00:00,00:01:00:00,00:00:30:00,00:01:00:00,00:10:00:12,NA,NA,NA,NA,00:07:43:48\n");
  const auto rows = st::server::ReadPhaseTable(p);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].first == "video01");
  const auto& a = rows[0].second;
  REQUIRE(a.segments.size() == 2);  // Clip is NA
  CHECK(a.segments[1].phase == "Calot dissection");
  CHECK(a.segments[1].end_s == Approx(600.48));
  CHECK(a.end_s == Approx(600.48));
}

TEST_CASE("broken phase tables name the file, line and problem", "[phase][io]") {
  const auto half = TempFile("half.csv", "ID,Prep-S,Prep-E\nvideo01,00:00:00:00,NA\n");
  CHECK_THROWS_WITH(st::server::ReadPhaseTable(half), Catch::Contains("half.csv:2") && Catch::Contains("both"));
  const auto backwards = TempFile("back.csv", "ID,Prep-S,Prep-E\nvideo01,00:01:00:00,00:00:10:00\n");
  CHECK_THROWS_WITH(st::server::ReadPhaseTable(backwards), Catch::Contains("before it starts"));
  const auto no_end = TempFile("noend.csv", "ID,Prep-S,Other\nvideo01,00:01:00:00,1\n");
  CHECK_THROWS_WITH(st::server::ReadPhaseTable(no_end), Catch::Contains("-E"));
  const auto columns = TempFile("cols.csv", "ID,Prep-S,Prep-E\nvideo01,00:00:00:00\n");
  CHECK_THROWS_WITH(st::server::ReadPhaseTable(columns), Catch::Contains("columns"));
}

TEST_CASE("ANVIL annotations are read, with the video as the procedure ID", "[phase][io]") {
  const std::string xml = R"(<?xml version="1.0"?><annotation><head><video src="abc123.mp4" master="true" /></head>
    <body><track name="operative steps" type="primary">
    <el index="0" start="726" end="744.5"><attribute name="step">submuc_inject</attribute></el>
    <el index="2" start="1051" end="3102"><attribute name="step"> tunnel </attribute></el>
    </track></body></annotation>)";
  const auto [id, ann] = st::server::ParseAnvil(xml, "abc123_02.anvil");
  CHECK(id == "abc123");
  REQUIRE(ann.segments.size() == 2);
  CHECK(ann.segments[0].end_s == Approx(744.5));
  CHECK(ann.segments[1].phase == "tunnel");
  CHECK(ann.end_s == 3102);
  CHECK_THROWS_WITH(st::server::ParseAnvil("<annotation><el start=\"1\"></el></annotation>", "bad.anvil"),
                    Catch::Contains("bad.anvil"));
  CHECK_THROWS_WITH(st::server::ParseAnvil("<html/>", "page.anvil"), Catch::Contains("not an ANVIL"));
  CHECK_THROWS_WITH(st::server::ParseAnvil("<annotation><el start=\"x\" end=\"2\"><attribute name=\"step\">a</attribute></el></annotation>", "t.anvil"),
                    Catch::Contains("start"));
}

TEST_CASE("the shared Cholec80 and POEM folders load as procedures annotated several times", "[phase][io]") {
  const auto dir = st::testing::shared_data() / "phases";
  ST_SKIP_WITHOUT(dir);
  const auto lengths = st::server::ReadVideoLengths(dir / "cholec80" / "cholec80_video_lengths_frames.csv");
  CHECK(lengths.size() == 80);
  CHECK(lengths.at("video01") == Approx(43326 / 25.0));
  const auto cholec = st::server::LoadPhaseData(dir / "cholec80", &lengths);
  REQUIRE(cholec.size() == 10);
  for (const auto& p : cholec) {
    CHECK(p.annotations.size() == 2);  // two surgeons
    CHECK(p.annotations[0].segments.size() == 7);
  }
  CHECK(cholec[0].annotations[0].end_s == Approx(1733.04));
  const auto poem = st::server::LoadPhaseData(dir / "poem");
  REQUIRE(poem.size() == 14);
  for (const auto& p : poem) CHECK(p.annotations.size() == 3);
  std::map<std::string, double> short_lengths = {{"video01", 60.0}};
  CHECK_THROWS_WITH(st::server::LoadPhaseData(dir / "cholec80", &short_lengths), Catch::Contains("video"));
}
