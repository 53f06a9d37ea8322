// Trials from tool CSV files: metrics from the project's own format, and bad input naming the line.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "analytics/metrics/session_metrics.h"
#include "server/io/eeg_csv.h"
#include "server/io/trial_loader.h"

namespace st::server {
namespace {

namespace fs = std::filesystem;

struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& text, const std::string& name = "trial.csv") {
    path = fs::temp_directory_path() / ("st_metrics_io_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path) << text;
  }
  ~TempFile() { fs::remove(path); }
};

const std::string kHeader = "frame,t_s,port,code,instrument,insertion_mm,tilt_deg,roll_deg,tip_x_mm,tip_y_mm,tip_z_mm,confidence\n";

std::string CircleCsv(int frames) {
  std::string s = kHeader;
  for (int k = 0; k <= frames; ++k) {
    const double a = 2 * std::numbers::pi * k / frames;
    char line[256];
    std::snprintf(line, sizeof line, "%d,%.6f,P1,red+blue,Maryland grasper,,,,%.4f,%.4f,120.0,0.9\n", k, k / 30.0,
                  30 * std::cos(a), 30 * std::sin(a));
    s += line;
    std::snprintf(line, sizeof line, "%d,%.6f,P2,,,,,,,,,\n", k, k / 30.0);
    s += line;
  }
  return s;
}

TEST_CASE("a tool CSV trial loads as tracks and gives the circle's path", "[metrics_io]") {
  const TempFile file(CircleCsv(300));
  const auto tracks = LoadTrialTracks(file.path);
  REQUIRE(tracks.size() == 1);  // the empty port yields no track
  CHECK(tracks[0].code == "red+blue");
  const auto m = analytics::ComputeSessionMetrics(tracks);
  CHECK(*m.find("path_length_mm") == Approx(2 * std::numbers::pi * 30).epsilon(0.001));
  CHECK_FALSE(m.bimanual);
}

TEST_CASE("bad tool CSV input names the line", "[metrics_io]") {
  const TempFile empty("", "empty.csv");
  CHECK_THROWS_WITH(LoadTrialTracks(empty.path, TrialFormat::kToolCsv), Catch::Contains("empty"));
  const TempFile nan_value(kHeader + "0,0.0,P1,red+red,,,,,1,2,3,0.9\n1,0.033,P1,red+red,,,,,nan,2,3,0.9\n", "nan.csv");
  CHECK_THROWS_WITH(LoadTrialTracks(nan_value.path), Catch::Contains(":3:") && Catch::Contains("tip_x_mm"));
  const TempFile backwards(kHeader + "0,1.0,P1,red+red,,,,,1,2,3,0.9\n1,0.5,P1,red+red,,,,,1,2,3,0.9\n", "back.csv");
  CHECK_THROWS_WITH(LoadTrialTracks(backwards.path), Catch::Contains(":3:") && Catch::Contains("backwards"));
  const TempFile columns(kHeader + "0,1.0,P1,red+red,,,,,1,2,3\n", "cols.csv");
  CHECK_THROWS_WITH(LoadTrialTracks(columns.path), Catch::Contains(":2:") && Catch::Contains("columns"));
  CHECK_THROWS_WITH(LoadTrialTracks("/nonexistent/trial.csv"), Catch::Contains("cannot be opened"));
  CHECK_THROWS_AS(ParseTrialFormat("xml"), std::invalid_argument);
}

TEST_CASE("a file not starting with the tool CSV header is read as JIGSAWS and errors name its line", "[metrics_io]") {
  const TempFile jig("0.1 0.2 0.3\n", "jig.txt");
  CHECK_THROWS_WITH(LoadTrialTracks(jig.path), Catch::Contains(":1:") && Catch::Contains("76 columns"));
}

}  // namespace
}  // namespace st::server

namespace st::server {
namespace {

TEST_CASE("EEG CSV reads eSense signals and names the line of bad rows", "[metrics_io]") {
  std::istringstream good("t_s,attention,meditation\n0,50,40\n1,60,45\n2,55,50\n");
  const auto eeg = ReadEegCsv(good, "eeg.csv");
  CHECK(eeg.t_us.size() == 3);
  CHECK(eeg.meditation[2] == 50);
  std::istringstream back("t_s,attention,meditation\n0,50,40\n0,60,45\n");
  CHECK_THROWS_WITH(ReadEegCsv(back, "eeg.csv"), Catch::Contains("eeg.csv:3:") && Catch::Contains("increase"));
  std::istringstream range("t_s,attention,meditation\n0,50,40\n1,160,45\n");
  CHECK_THROWS_WITH(ReadEegCsv(range, "eeg.csv"), Catch::Contains("eeg.csv:3:") && Catch::Contains("attention"));
  std::istringstream nan("t_s,attention,meditation\n0,50,40\n1,nan,45\n");
  CHECK_THROWS_WITH(ReadEegCsv(nan, "eeg.csv"), Catch::Contains("eeg.csv:3:"));
}

}  // namespace
}  // namespace st::server
