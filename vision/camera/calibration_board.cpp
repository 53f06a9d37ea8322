#include "vision/camera/calibration_board.h"

#include <opencv2/aruco/dictionary.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace st::vision {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

double positive_mm(const std::string& text, const std::string& what, const std::string& spec) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && v > 0 && v < 1e5) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("board '" + spec + "': " + what + " must be a positive length in mm, got '" + text + "'");
}

}  // namespace

int ArucoDictionaryId(const std::string& name) {
  static const std::pair<const char*, int> kNames[] = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},     {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},   {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},     {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_5X5_250", cv::aruco::DICT_5X5_250},   {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},     {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},   {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},     {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
      {"DICT_7X7_250", cv::aruco::DICT_7X7_250},   {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
      {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},  {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
      {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10}, {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
  };
  for (const auto& [n, id] : kNames)
    if (name == n) return id;
  return -1;
}

BoardSpec BoardSpec::Parse(const std::string& spec) {
  const auto parts = split(spec, ':');
  if (parts.empty()) throw std::invalid_argument("board spec is empty");
  BoardSpec b;
  if (parts[0] == "chessboard") {
    if (parts.size() != 3)
      throw std::invalid_argument("board '" + spec + "': expected chessboard:COLSxROWS:SQUARE_MM");
    b.kind = Kind::kChessboard;
  } else if (parts[0] == "charuco") {
    if (parts.size() != 5)
      throw std::invalid_argument("board '" + spec + "': expected charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICTIONARY");
    b.kind = Kind::kCharuco;
  } else {
    throw std::invalid_argument("board '" + spec + "': kind must be chessboard or charuco, got '" + parts[0] + "'");
  }
  const auto dims = split(parts[1], 'x');
  try {
    if (dims.size() != 2) throw std::invalid_argument("");
    std::size_t ux = 0, uy = 0;
    b.squares_x = std::stoi(dims[0], &ux);
    b.squares_y = std::stoi(dims[1], &uy);
    if (ux != dims[0].size() || uy != dims[1].size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("board '" + spec + "': size must be COLSxROWS, got '" + parts[1] + "'");
  }
  if (b.squares_x < 3 || b.squares_y < 3 || b.squares_x > 200 || b.squares_y > 200)
    throw std::invalid_argument("board '" + spec + "': needs at least 3x3 squares, got " + parts[1]);
  b.square_mm = positive_mm(parts[2], "square size", spec);
  if (b.kind == Kind::kCharuco) {
    b.marker_mm = positive_mm(parts[3], "marker size", spec);
    if (b.marker_mm >= b.square_mm)
      throw std::invalid_argument("board '" + spec + "': marker size must be smaller than the square size");
    b.dictionary = parts[4];
    b.dictionary_id = ArucoDictionaryId(b.dictionary);
    if (b.dictionary_id < 0) throw std::invalid_argument("board '" + spec + "': unknown dictionary '" + b.dictionary + "'");
  }
  return b;
}

std::string BoardSpec::ToString() const {
  std::ostringstream os;
  os << (kind == Kind::kChessboard ? "chessboard:" : "charuco:") << squares_x << 'x' << squares_y << ':' << square_mm;
  if (kind == Kind::kCharuco) os << ':' << marker_mm << ':' << dictionary;
  return os.str();
}

}  // namespace st::vision
