#include "server/io/tool_csv.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "server/io/csv.h"

namespace st::server {

namespace {

constexpr const char* kHeader =
    "frame,t_s,port,code,instrument,insertion_mm,tilt_deg,roll_deg,tip_x_mm,tip_y_mm,tip_z_mm,confidence";

}  // namespace

std::vector<ToolRow> ReadToolCsv(std::istream& in, const std::string& source) {
  std::vector<ToolRow> rows;
  std::string line;
  long long line_no = 0;
  bool header_seen = false;
  std::map<std::string, std::int64_t> last_t_by_port;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header_seen) {
      if (line != kHeader)
        throw std::invalid_argument(source + ":" + std::to_string(line_no) + ": header must be '" + kHeader + "'");
      header_seen = true;
      continue;
    }
    const CsvLine f(line, source, line_no);
    f.expect_columns(12);
    ToolRow row;
    row.frame = f.integer(0, "frame");
    auto& s = row.sample;
    s.t_us = f.time_us(1, "t_s");
    s.port = f.text(2);
    if (s.port.empty()) f.fail(2, "port", "must not be empty");
    s.code = f.text(3);
    s.instrument = f.text(4);
    s.insertion_mm = f.optional_number(5, "insertion_mm");
    s.tilt_deg = f.optional_number(6, "tilt_deg");
    s.roll_deg = f.optional_number(7, "roll_deg");
    s.tip_in_room_mm = {f.optional_number(8, "tip_x_mm"), f.optional_number(9, "tip_y_mm"), f.optional_number(10, "tip_z_mm")};
    s.confidence = f.optional_number(11, "confidence");
    if (std::isnan(s.confidence)) s.confidence = 0.0;
    if (s.confidence < 0 || s.confidence > 1) f.fail(11, "confidence", "must be in [0, 1]");
    auto [it, inserted] = last_t_by_port.emplace(s.port, s.t_us);
    if (!inserted) {
      if (s.t_us < it->second) f.fail(1, "t_s", "goes backwards for port " + s.port);
      it->second = s.t_us;
    }
    rows.push_back(std::move(row));
  }
  if (!header_seen) throw std::invalid_argument(source + ": empty file, expected the tool CSV header");
  return rows;
}

std::vector<ToolRow> ReadToolCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  return ReadToolCsv(in, path.string());
}

void WriteToolCsvHeader(std::ostream& out) { out << kHeader << "\n"; }

void WriteToolCsvRow(std::ostream& out, const ToolRow& row) {
  const auto& s = row.sample;
  auto num = [&](double v, int precision) {
    if (std::isfinite(v)) out << std::fixed << std::setprecision(precision) << v;
  };
  out << row.frame << ',';
  num(static_cast<double>(s.t_us) * 1e-6, 6);
  out << ',' << s.port << ',' << s.code << ',' << s.instrument << ',';
  num(s.insertion_mm, 3);
  out << ',';
  num(s.tilt_deg, 3);
  out << ',';
  num(s.roll_deg, 2);
  for (int i = 0; i < 3; ++i) {
    out << ',';
    num(s.tip_in_room_mm[i], 3);
  }
  out << ',';
  num(s.confidence, 3);
  out << '\n';
}

}  // namespace st::server
