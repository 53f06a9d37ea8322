// A small declarative argument parser shared by every command, so that all of them answer --help,
// reject unknown options and missing values the same way, with one clear line.
// Thread-safety: an Args object is confined to the thread that parses with it.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace st::cli {

// Bad command-line usage; main prints "smart-trocar <command>: <message>" and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by parse() when --help was given after the help text went to stdout; main exits 0.
struct HelpShown {};

class Args {
 public:
  // usage: the synopsis line, e.g. "smart-trocar track --camera CAM ... --out FILE".
  // description: a paragraph shown under it.
  Args(std::string usage, std::string description);

  // Declares an option taking a value. default_value empty and required=false means "absent unless given".
  Args& option(const std::string& name, const std::string& metavar, const std::string& help,
               std::optional<std::string> default_value = std::nullopt, bool required = false);
  // Declares an option that may repeat (each occurrence collects one value).
  Args& repeated(const std::string& name, const std::string& metavar, const std::string& help);
  // Declares a boolean flag.
  Args& flag(const std::string& name, const std::string& help);
  // Declares positional arguments: min_count..max_count (max -1 = unbounded).
  Args& positionals(const std::string& metavar, const std::string& help, int min_count, int max_count);

  // Parses; throws UsageError or HelpShown.
  void parse(const std::vector<std::string>& args);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  // throws UsageError when absent
  std::optional<std::string> get_optional(const std::string& name) const;
  std::vector<std::string> get_all(const std::string& name) const;
  bool is_set(const std::string& flag_name) const;
  // Numeric getters naming the option in their error.
  double get_double(const std::string& name) const;
  long long get_int(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  std::string help_text() const;

 private:
  struct Spec {
    std::string metavar, help;
    std::optional<std::string> default_value;
    bool required = false, is_flag = false, is_repeated = false;
  };
  std::string usage_, description_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::string positional_metavar_, positional_help_;
  int positional_min_ = 0, positional_max_ = 0;
  std::vector<std::string> positional_;
};

}  // namespace st::cli
