// One line of a comma-separated file, split into fields, with typed getters whose errors name the
// source, line, column and field. Shared by every CSV reader so that all of them report alike.
// Quoting is not supported: the project's CSV formats carry no commas inside fields.
// Thread-safety: a value confined to the parsing thread.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace st::server {

class CsvLine {
 public:
  CsvLine(const std::string& line, std::string source, long long line_no, char separator = ',');

  std::size_t size() const { return fields_.size(); }
  void expect_columns(std::size_t n) const;  // throws naming the count found
  const std::string& text(std::size_t i) const;
  double number(std::size_t i, const std::string& name) const;           // finite, required
  double optional_number(std::size_t i, const std::string& name) const;  // NaN when empty
  long long integer(std::size_t i, const std::string& name) const;
  std::int64_t time_us(std::size_t i, const std::string& name) const;    // seconds in the file
  [[noreturn]] void fail(std::size_t i, const std::string& name, const std::string& what) const;

 private:
  std::vector<std::string> fields_;
  std::string source_;
  long long line_no_;
};

}  // namespace st::server
