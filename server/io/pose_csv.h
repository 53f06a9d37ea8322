// The pose CSV of DESIGN.md: frame,t_s,valid,x_mm,y_mm,z_mm,qw,qx,qy,qz,rms_px,points, one row per input
// frame, room_from_camera (camera centre in the room and rotation); valid=0 rows where no pose was found.
// Thread-safety: free functions.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace st::server {

struct PoseRow {
  long long frame = 0;
  std::int64_t t_us = 0;
  bool valid = false;
  Eigen::Isometry3d room_from_camera = Eigen::Isometry3d::Identity();
  double rms_px = 0;
  int points = 0;
};

void WritePoseCsvHeader(std::ostream& out);
void WritePoseCsvRow(std::ostream& out, const PoseRow& row);
// Throws std::invalid_argument naming the line for a malformed file.
std::vector<PoseRow> ReadPoseCsv(std::istream& in, const std::string& source);

}  // namespace st::server
