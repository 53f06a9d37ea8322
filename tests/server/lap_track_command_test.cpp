// `smart-trocar track --endoscope` end to end on drawn frames: the endo CSV has its documented header, one
// row per instrument per frame (an empty one, with the same columns, for a frame without any), a 3D tip
// near the drawn one; without --endoscope the command says that trocar tracking is not in this build.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tests/support.h"
#include "vision/camera/camera_model.h"
#include "vision/endoscope/shaft_drawing.h"

namespace fs = std::filesystem;

TEST_CASE("track --endoscope writes the endo CSV of drawn frames", "[server][lap][track]") {
  const fs::path dir = fs::temp_directory_path() / "st_lap_track_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const auto camera = st::vision::PinholeCamera::FromFieldOfView(720, 576, 70.0 * 3.14159265358979 / 180.0);
  st::vision::SaveCamera(camera, dir / "camera.yaml");
  st::vision::DrawnShaft shaft;
  shaft.tip_in_camera_mm = Eigen::Vector3d(-5, 4, 90);
  shaft.dir_to_handle = Eigen::Vector3d(1, -0.4, -0.35);
  for (int i = 0; i < 3; ++i) {
    cv::Mat image = st::vision::DrawTissueBackground(cv::Size(720, 576), 40 + i);
    st::vision::DrawShaft(image, camera, shaft);
    std::ostringstream name;
    name << "f" << i << ".png";
    cv::imwrite((dir / "frames" / name.str()).string(), image);
  }
  cv::imwrite((dir / "frames" / "f3.png").string(), cv::Mat::zeros(576, 720, CV_8UC3));  // no instrument: an empty row
  const std::string exe = (st::testing::binary_dir() / "smart-trocar").string();
  std::ostringstream cmd;
  cmd << exe << " track --endoscope --camera " << (dir / "camera.yaml").string() << " --frames " << (dir / "frames").string()
      << " --out " << (dir / "endo.csv").string() << " 2>/dev/null";
  REQUIRE(std::system(cmd.str().c_str()) == 0);
  std::ifstream in(dir / "endo.csv");
  std::string header, line;
  std::getline(in, header);
  CHECK(header.rfind("frame,t_s,track_id,tip_x_px,tip_y_px", 0) == 0);
  CHECK(header.find(",head_x_px,head_y_px,insertion_id") != std::string::npos);
  int rows = 0, empty_rows = 0;
  const auto commas = [](const std::string& text) { return std::count(text.begin(), text.end(), ','); };
  while (std::getline(in, line)) {
    ++rows;
    CHECK(commas(line) == commas(header));  // every row has the header's columns, an empty one too
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() <= 2 || f[2].empty()) {  // no track id: the frame without instruments
      ++empty_rows;
      continue;
    }
    REQUIRE(f.size() >= 19);
    REQUIRE_FALSE(f[18].empty());
    const Eigen::Vector3d tip(std::stod(f[16]), std::stod(f[17]), std::stod(f[18]));
    CHECK((tip - shaft.tip_in_camera_mm).norm() < 3.0);  // the monocular 3D tolerance
  }
  CHECK(rows == 4);
  CHECK(empty_rows == 1);
  std::ostringstream trocar;
  trocar << exe << " track --frames " << (dir / "frames").string() << " --out " << (dir / "x.csv").string() << " 2>/dev/null";
  CHECK(std::system(trocar.str().c_str()) != 0);
  fs::remove_all(dir);
}
