#include "server/io/forceps_csv.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <stdexcept>

#include "server/io/csv_rows.h"

namespace st::server {

const char* const kForcepsCsvHeader =
    "frame,t_s,found,left_x_px,left_y_px,right_x_px,right_y_px,joint_x_px,joint_y_px,shaft_angle_deg,opening_deg,confidence";

namespace {
constexpr std::size_t kColumns = 12;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void WriteForcepsCsvRow(std::ostream& out, const ForcepsRow& row) {
  out << row.frame << "," << std::fixed << std::setprecision(4) << static_cast<double>(row.t_us) * 1e-6 << "," << (row.found ? 1 : 0);
  if (!row.found) {
    out << ",,,,,,,,,\n";
    return;
  }
  out << std::setprecision(2);
  for (const Eigen::Vector2d* p : {&row.left_px, &row.right_px, &row.joint_px}) out << "," << p->x() << "," << p->y();
  out << "," << row.shaft_angle_deg << "," << row.opening_deg << "," << std::setprecision(3) << row.confidence << "\n";
  out.unsetf(std::ios::floatfield);
}

analytics::GripperSignal ReadForcepsGripper(std::istream& in, const std::string& source) {
  analytics::GripperSignal signal;
  ForEachCsvRow(in, source, kForcepsCsvHeader, [&](const CsvLine& f) {
    f.expect_columns(kColumns);
    const auto t = f.time_us(1, "t_s");
    if (!signal.t_us.empty() && t <= signal.t_us.back()) f.fail(1, "t_s", "must increase");
    const long long found = f.integer(2, "found");
    if (found != 0 && found != 1) f.fail(2, "found", "must be 0 or 1");
    double opening = analytics::InstrumentSample::kUnknown;
    if (found == 1) {
      const double deg = f.number(10, "opening_deg");
      if (deg < 0 || deg > 180) f.fail(10, "opening_deg", "must be in 0..180");
      opening = deg * kPi / 180.0;
    }
    signal.t_us.push_back(t);
    signal.opening_rad.push_back(opening);
  });
  if (signal.t_us.empty()) throw std::invalid_argument(source + ": needs the header and at least 1 row");
  return signal;
}

analytics::GripperSignal ReadForcepsGripper(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadForcepsGripper(in, path.string());
}

}  // namespace st::server
