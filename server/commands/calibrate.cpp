// smart-trocar calibrate: camera intrinsics from photos of a chessboard or ChArUco board, or with --pivot the
// incision point from a pivoting pose sequence (calibrate_pivot.cpp).
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/commands/calibrate_pivot.h"
#include "vision/camera/calibration.h"

namespace {

int Calibrate(const std::vector<std::string>& argv) {
  if (std::find(argv.begin(), argv.end(), "--pivot") != argv.end()) return st::cli::CalibratePivot(argv);
  st::cli::Args args("smart-trocar calibrate --board SPEC --out camera.yaml IMAGE...",
                     "Calibrates a camera from photos of a board and writes an OpenCV camera file (YAML or JSON by\n"
                     "extension) with avg_reprojection_error and per-view errors. Boards:\n"
                     "  chessboard:COLSxROWS:SQUARE_MM                    (squares across and down; 9x6 has 8x5 inner corners)\n"
                     "  charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICTIONARY  (e.g. charuco:5x7:40:20:DICT_6X6_250)\n"
                     "Images where the board cannot be used are listed with the reason; too few usable views is an error.\n"
                     "smart-trocar calibrate --pivot POSES ... fits the incision point instead (see its --help).");
  args.option("board", "SPEC", "board specification", std::nullopt, true)
      .option("out", "FILE", "camera file to write (.yaml, .yml, .json)", std::nullopt, true)
      .option("min-views", "N", "fewest usable views to accept", "3")
      .positionals("IMAGE...", "board photos, all of one size", 1, -1);
  args.parse(argv);

  const st::vision::BoardSpec board = st::vision::BoardSpec::Parse(args.get("board"));
  st::vision::CalibrationOptions options;
  options.min_views = static_cast<int>(args.get_int("min-views"));
  if (const std::string problem = options.Check(); !problem.empty()) throw st::cli::UsageError(problem);
  const std::filesystem::path out = args.get("out");
  {
    const std::string ext = out.extension().string();
    if (ext != ".yaml" && ext != ".yml" && ext != ".json")
      throw st::cli::UsageError("--out must end in .yaml, .yml or .json, got '" + out.string() + "'");
  }

  std::vector<st::vision::BoardView> views;
  cv::Size size;
  for (const auto& path : args.positional()) {
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    st::vision::BoardView view;
    if (image.empty()) {
      view.name = path;
      view.reason = "cannot be read as an image";
    } else if (size.area() > 0 && image.size() != size) {
      view.name = path;
      view.reason = "size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + " differs from the first image's " +
                    std::to_string(size.width) + "x" + std::to_string(size.height);
    } else {
      if (size.area() == 0) size = image.size();
      view = st::vision::DetectBoard(image, board, path, options);
    }
    views.push_back(std::move(view));
  }
  if (size.area() == 0) throw std::invalid_argument("none of the images could be read");

  const auto result = st::vision::Calibrate(std::move(views), size, options);
  st::vision::SaveCamera(result.camera, out);

  const auto& c = result.camera;
  std::cout << std::fixed << std::setprecision(4);
  for (const auto& v : result.views) {
    if (v.usable) std::cout << "  used      " << v.name << "  " << v.image_points.size() << " corners, rms " << v.rms_px << " px\n";
    else std::cout << "  rejected  " << v.name << ": " << v.reason << "\n";
  }
  std::cout << "views used " << result.usable_views << " of " << result.views.size() << ", rms " << *c.avg_reprojection_error
            << " px\nfx " << c.fx << "  fy " << c.fy << "  cx " << c.cx << "  cy " << c.cy << "\n"
            << "k1 " << c.distortion[0] << "  k2 " << c.distortion[1] << "  p1 " << c.distortion[2] << "  p2 "
            << c.distortion[3] << "  k3 " << c.distortion[4] << "\nwrote " << out.string() << "\n";
  return 0;
}

const st::cli::RegisterCommand kCalibrate("", "calibrate", "camera intrinsics from chessboard or ChArUco photos; --pivot: the incision point from a pivoting pose CSV", Calibrate);

}  // namespace
