#include "server/io/csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace st::server {

CsvLine::CsvLine(const std::string& line, std::string source, long long line_no, char separator)
    : source_(std::move(source)), line_no_(line_no) {
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    std::string field = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r')) field.pop_back();
    std::size_t lead = 0;
    while (lead < field.size() && (field[lead] == ' ' || field[lead] == '\t')) ++lead;
    fields_.push_back(field.substr(lead));
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

void CsvLine::expect_columns(std::size_t n) const {
  if (fields_.size() != n)
    throw std::invalid_argument(source_ + ":" + std::to_string(line_no_) + ": expected " + std::to_string(n) +
                                " columns, found " + std::to_string(fields_.size()));
}

const std::string& CsvLine::text(std::size_t i) const {
  if (i >= fields_.size())
    throw std::invalid_argument(source_ + ":" + std::to_string(line_no_) + ": missing column " + std::to_string(i + 1));
  return fields_[i];
}

void CsvLine::fail(std::size_t i, const std::string& name, const std::string& what) const {
  throw std::invalid_argument(source_ + ":" + std::to_string(line_no_) + ": column " + std::to_string(i + 1) + " (" +
                              name + ") " + what);
}

double CsvLine::optional_number(std::size_t i, const std::string& name) const {
  const std::string& s = text(i);
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) fail(i, name, "is not a number: '" + s + "'");
  if (!std::isfinite(v)) fail(i, name, "is not finite: '" + s + "'");
  return v;
}

double CsvLine::number(std::size_t i, const std::string& name) const {
  const double v = optional_number(i, name);
  if (std::isnan(v)) fail(i, name, "is empty");
  return v;
}

long long CsvLine::integer(std::size_t i, const std::string& name) const {
  const std::string& s = text(i);
  long long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) fail(i, name, "is not an integer: '" + s + "'");
  return v;
}

std::int64_t CsvLine::time_us(std::size_t i, const std::string& name) const {
  const double s = number(i, name);
  if (std::fabs(s) > 1e9) fail(i, name, "is out of range");
  return static_cast<std::int64_t>(std::llround(s * 1e6));
}

}  // namespace st::server
