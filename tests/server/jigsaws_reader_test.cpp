// JIGSAWS kinematics and meta readers: the layout of the format and errors that name the line.
#include <catch2/catch.hpp>
#include <sstream>

#include "server/io/jigsaws.h"

namespace st::server {
namespace {

// One kinematics line whose PSM1 tip is (x, y, z) m, rotation identity, gripper g; other columns 0.
std::string Line(double x, double y, double z, double g, int columns = 76) {
  std::ostringstream s;
  for (int c = 1; c <= columns; ++c) {
    double v = 0;
    if (c == 39) v = x;
    if (c == 40) v = y;
    if (c == 41) v = z;
    if (c == 42 || c == 46 || c == 50) v = 1;  // PSM1 rotation identity
    if (c == 61 || c == 65 || c == 69) v = 1;  // PSM2 rotation identity
    if (c == 57) v = g;
    if (c == 58) v = -x;
    s << "     " << v;
  }
  return s.str() + " \n";
}

TEST_CASE("JIGSAWS kinematics give two tracks in mm at 30 Hz with gripper and tool axis", "[jigsaws]") {
  std::istringstream in(Line(0.01, 0.02, 0.03, 0.5) + Line(0.011, 0.02, 0.03, 0.6) + "\n" + Line(0.012, 0.02, 0.03, 0.7));
  const auto tracks = ReadJigsawsKinematics(in, "k.txt");
  REQUIRE(tracks.size() == 2);
  CHECK(tracks[0].port == "PSM1");
  CHECK(tracks[1].port == "PSM2");
  REQUIRE(tracks[0].size() == 3);
  CHECK(tracks[0].tip_mm[0].isApprox(Eigen::Vector3d(10, 20, 30)));
  CHECK(tracks[1].tip_mm[2].x() == Approx(-12));
  CHECK(tracks[0].t_us[2] == 66667);
  CHECK(tracks[0].gripper_rad[1] == Approx(0.6));
  CHECK(tracks[0].axis[0].isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST_CASE("bad JIGSAWS kinematics name the file and line", "[jigsaws]") {
  std::istringstream empty("");
  CHECK_THROWS_WITH(ReadJigsawsKinematics(empty, "k.txt"), Catch::Contains("k.txt") && Catch::Contains("empty"));
  std::istringstream short_line(Line(0, 0, 0, 0) + Line(0, 0, 0, 0, 75));
  CHECK_THROWS_WITH(ReadJigsawsKinematics(short_line, "k.txt"), Catch::Contains("k.txt:2:") && Catch::Contains("found 75"));
  std::istringstream long_line(Line(0, 0, 0, 0, 77));
  CHECK_THROWS_WITH(ReadJigsawsKinematics(long_line, "k.txt"), Catch::Contains("k.txt:1:") && Catch::Contains("76 columns"));
  std::string nan_line = Line(0, 0, 0, 0);
  nan_line.replace(nan_line.find("0"), 1, "nan");
  std::istringstream nan_in(Line(0, 0, 0, 0) + Line(0, 0, 0, 0) + nan_line);
  CHECK_THROWS_WITH(ReadJigsawsKinematics(nan_in, "k.txt"), Catch::Contains("k.txt:3:") && Catch::Contains("column 1"));
  std::istringstream text(Line(0, 0, 0, 0) + "0.1 abc");
  CHECK_THROWS_WITH(ReadJigsawsKinematics(text, "k.txt"), Catch::Contains("k.txt:2:") && Catch::Contains("'abc'"));
}

TEST_CASE("JIGSAWS meta rows give trial, level and GRS, and bad rows name the line", "[jigsaws]") {
  std::istringstream in("Suturing_B001\t\tN\t13\t\t3\t2\t1\t2\t2\t3\r\nSuturing_D002\t\tE\t18\t\t2\t3\t3\t4\t3\t3\r\n\r\n");
  const auto rows = ReadJigsawsMeta(in, "meta.txt");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].trial == "Suturing_D002");
  CHECK(rows[1].level == "E");
  CHECK(rows[1].grs_total == 18);
  CHECK(rows[1].grs_items.size() == 6);
  std::istringstream bad_level("Suturing_B001\t\tX\t13\r\n");
  CHECK_THROWS_WITH(ReadJigsawsMeta(bad_level, "meta.txt"), Catch::Contains("meta.txt:1:") && Catch::Contains("level"));
  std::istringstream bad_grs("Suturing_B001\t\tN\t13\r\nSuturing_B002\t\tN\tmany\r\n");
  CHECK_THROWS_WITH(ReadJigsawsMeta(bad_grs, "meta.txt"), Catch::Contains("meta.txt:2:"));
}

TEST_CASE("JIGSAWS trial names give task, user and supertrial", "[jigsaws]") {
  const auto n = ParseJigsawsTrialName("Knot_Tying_C003");
  REQUIRE(n);
  CHECK(n->task == "Knot_Tying");
  CHECK(n->user == "C");
  CHECK(n->supertrial == 3);
  CHECK_FALSE(ParseJigsawsTrialName("Suturing"));
  CHECK_FALSE(ParseJigsawsTrialName("Suturing_B01"));
}

}  // namespace
}  // namespace st::server
