#include "server/io/csv_rows.h"

#include <istream>
#include <stdexcept>

namespace st::server {

long long ForEachCsvRow(std::istream& in, const std::string& source, const std::string& header,
                        const std::function<void(const CsvLine&)>& row) {
  std::string line;
  long long line_no = 0, rows = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header_seen) {
      if (line != header) throw std::invalid_argument(source + ":" + std::to_string(line_no) + ": header must be '" + header + "'");
      header_seen = true;
      continue;
    }
    row(CsvLine(line, source, line_no));
    ++rows;
  }
  if (!header_seen) throw std::invalid_argument(source + ": empty file, expected the header '" + header + "'");
  return rows;
}

}  // namespace st::server
