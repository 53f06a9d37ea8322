// The forceps CSV of `smart-trocar track --forceps` (the articulated forceps tracker on laparoscope video):
//   frame,t_s,found,left_x_px,left_y_px,right_x_px,right_y_px,joint_x_px,joint_y_px,shaft_angle_deg,opening_deg,confidence
// one row per input frame; found=0 rows (instrument lost or out of view) leave the part and angle fields
// empty. Parts in image px, shaft_angle_deg the image direction joint -> shaft (atan2(dy, dx)),
// opening_deg the 3D jaw opening. Read back as the gripper signal for `analyze --gripper`.
// Thread-safety: free functions.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "analytics/trajectory/gripper_signal.h"

namespace st::server {

struct ForcepsRow {
  long long frame = 0;
  std::int64_t t_us = 0;
  bool found = false;
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero(), right_px = Eigen::Vector2d::Zero(), joint_px = Eigen::Vector2d::Zero();
  double shaft_angle_deg = 0, opening_deg = 0, confidence = 0;
};

extern const char* const kForcepsCsvHeader;
void WriteForcepsCsvRow(std::ostream& out, const ForcepsRow& row);

// The opening of every row in radians (NaN where found=0). Throws std::invalid_argument naming the line and
// column of the first problem: header, column count, number, found not 0/1, opening outside 0..180 degrees,
// time not increasing, no row.
analytics::GripperSignal ReadForcepsGripper(std::istream& in, const std::string& source);
analytics::GripperSignal ReadForcepsGripper(const std::filesystem::path& path);

}  // namespace st::server
