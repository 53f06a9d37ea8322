#include "server/io/pose_csv.h"

#include <cmath>
#include <iomanip>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "server/io/csv.h"

namespace st::server {

namespace {
constexpr const char* kHeader = "frame,t_s,valid,x_mm,y_mm,z_mm,qw,qx,qy,qz,rms_px,points";
}

void WritePoseCsvHeader(std::ostream& out) { out << kHeader << "\n"; }

void WritePoseCsvRow(std::ostream& out, const PoseRow& row) {
  out << row.frame << ',' << std::fixed << std::setprecision(6) << static_cast<double>(row.t_us) * 1e-6 << ','
      << (row.valid ? 1 : 0);
  if (row.valid) {
    const Eigen::Vector3d c = row.room_from_camera.translation();
    const Eigen::Quaterniond q(row.room_from_camera.linear());
    out << std::setprecision(4) << ',' << c.x() << ',' << c.y() << ',' << c.z() << std::setprecision(9) << ',' << q.w()
        << ',' << q.x() << ',' << q.y() << ',' << q.z() << std::setprecision(4) << ',' << row.rms_px << ',' << row.points;
  } else {
    out << ",,,,,,,,," << row.points;
  }
  out << '\n';
}

std::vector<PoseRow> ReadPoseCsv(std::istream& in, const std::string& source) {
  std::vector<PoseRow> rows;
  std::string line;
  long long n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header) {
      if (line != kHeader) throw std::invalid_argument(source + ":" + std::to_string(n) + ": header must be '" + kHeader + "'");
      header = true;
      continue;
    }
    const CsvLine f(line, source, n);
    f.expect_columns(12);
    PoseRow r;
    r.frame = f.integer(0, "frame");
    r.t_us = f.time_us(1, "t_s");
    r.valid = f.integer(2, "valid") != 0;
    r.points = static_cast<int>(f.integer(11, "points"));
    if (r.valid) {
      r.room_from_camera.translation() = Eigen::Vector3d(f.number(3, "x_mm"), f.number(4, "y_mm"), f.number(5, "z_mm"));
      Eigen::Quaterniond q(f.number(6, "qw"), f.number(7, "qx"), f.number(8, "qy"), f.number(9, "qz"));
      if (std::abs(q.norm() - 1.0) > 1e-3) f.fail(6, "qw", "quaternion is not unit length");
      r.room_from_camera.linear() = q.normalized().toRotationMatrix();
      r.rms_px = f.number(10, "rms_px");
    }
    rows.push_back(r);
  }
  if (!header) throw std::invalid_argument(source + ": empty file, expected the pose CSV header");
  return rows;
}

}  // namespace st::server
