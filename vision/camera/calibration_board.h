// Calibration boards: the spec string of `smart-trocar calibrate --board` and the 3D corner layout.
//   chessboard:COLSxROWS:SQUARE_MM                      e.g. chessboard:9x6:25
//   charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICTIONARY    e.g. charuco:5x7:40:20:DICT_6X6_250
// COLS and ROWS count squares across and down; a chessboard of 9x6 squares has 8x5 inner corners.
// Board coordinates: mm, origin at the first inner corner (chessboard) or at the board's corner
// (ChArUco, as OpenCV places it), z = 0 on the board.
// Thread-safety: a BoardSpec is a value.
#pragma once
#include <string>

namespace st::vision {

struct BoardSpec {
  enum class Kind { kChessboard, kCharuco };
  Kind kind = Kind::kChessboard;
  int squares_x = 0, squares_y = 0;  // squares across and down
  double square_mm = 0;
  double marker_mm = 0;    // ChArUco only
  std::string dictionary;  // ChArUco only, an OpenCV name such as DICT_6X6_250
  int dictionary_id = -1;  // cv::aruco::PREDEFINED_DICTIONARY_NAME

  // Parses a spec; throws std::invalid_argument saying which part is wrong.
  static BoardSpec Parse(const std::string& spec);
  std::string ToString() const;
  int inner_corners_x() const { return squares_x - 1; }
  int inner_corners_y() const { return squares_y - 1; }
};

// The OpenCV predefined dictionary id of a name such as "DICT_6X6_250"; -1 when unknown.
int ArucoDictionaryId(const std::string& name);

}  // namespace st::vision
