#include "server/cli/args.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

namespace st::cli {

Args::Args(std::string usage, std::string description)
    : usage_(std::move(usage)), description_(std::move(description)) {}

Args& Args::option(const std::string& name, const std::string& metavar, const std::string& help,
                   std::optional<std::string> default_value, bool required) {
  specs_[name] = Spec{metavar, help, std::move(default_value), required, false, false};
  order_.push_back(name);
  return *this;
}

Args& Args::repeated(const std::string& name, const std::string& metavar, const std::string& help) {
  specs_[name] = Spec{metavar, help, std::nullopt, false, false, true};
  order_.push_back(name);
  return *this;
}

Args& Args::flag(const std::string& name, const std::string& help) {
  specs_[name] = Spec{"", help, std::nullopt, false, true, false};
  order_.push_back(name);
  return *this;
}

Args& Args::positionals(const std::string& metavar, const std::string& help, int min_count, int max_count) {
  positional_metavar_ = metavar;
  positional_help_ = help;
  positional_min_ = min_count;
  positional_max_ = max_count;
  return *this;
}

void Args::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << help_text();
      throw HelpShown{};
    }
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> inline_value;
      if (auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      auto it = specs_.find(name);
      if (it == specs_.end()) throw UsageError("unknown option --" + name + " (see --help)");
      if (it->second.is_flag) {
        if (inline_value) throw UsageError("option --" + name + " takes no value");
        values_[name] = {"1"};
        continue;
      }
      std::string value;
      if (inline_value) {
        value = *inline_value;
      } else {
        if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value " + it->second.metavar);
        value = args[++i];
      }
      if (it->second.is_repeated) {
        values_[name].push_back(value);
      } else {
        if (values_.count(name)) throw UsageError("option --" + name + " given twice");
        values_[name] = {value};
      }
      continue;
    }
    positional_.push_back(a);
  }
  for (const auto& [name, spec] : specs_)
    if (spec.required && !values_.count(name)) throw UsageError("missing required option --" + name);
  const int n = static_cast<int>(positional_.size());
  if (n < positional_min_) {
    throw UsageError(positional_max_ == 0 ? "unexpected arguments"
                                          : "missing " + (positional_metavar_.empty() ? "argument" : positional_metavar_));
  }
  if (positional_max_ >= 0 && n > positional_max_) throw UsageError("unexpected argument '" + positional_[positional_max_] + "'");
}

bool Args::has(const std::string& name) const {
  if (values_.count(name)) return true;
  auto it = specs_.find(name);
  return it != specs_.end() && it->second.default_value.has_value();
}

std::optional<std::string> Args::get_optional(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second.front();
  if (auto it = specs_.find(name); it != specs_.end()) return it->second.default_value;
  return std::nullopt;
}

std::string Args::get(const std::string& name) const {
  auto v = get_optional(name);
  if (!v) throw UsageError("missing option --" + name);
  return *v;
}

std::vector<std::string> Args::get_all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

bool Args::is_set(const std::string& flag_name) const { return values_.count(flag_name) > 0; }

double Args::get_double(const std::string& name) const {
  const std::string s = get(name);
  try {
    std::size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw UsageError("option --" + name + " needs a number, got '" + s + "'");
  }
}

long long Args::get_int(const std::string& name) const {
  const std::string s = get(name);
  long long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    throw UsageError("option --" + name + " needs an integer, got '" + s + "'");
  return v;
}

std::string Args::help_text() const {
  std::ostringstream os;
  os << "usage: " << usage_ << "\n";
  if (!description_.empty()) os << "\n" << description_ << "\n";
  if (!order_.empty() || !positional_help_.empty()) os << "\noptions:\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.is_flag ? "" : " " + s.metavar);
    os << left;
    if (left.size() < 28) os << std::string(28 - left.size(), ' ');
    else os << "\n" << std::string(28, ' ');
    os << s.help;
    if (s.required) os << " (required)";
    if (s.default_value && !s.default_value->empty()) os << " (default " << *s.default_value << ")";
    if (s.is_repeated) os << " (may repeat)";
    os << "\n";
  }
  if (!positional_help_.empty()) {
    std::string left = "  " + positional_metavar_;
    os << left << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ') << positional_help_ << "\n";
  }
  os << "  --help                    show this help\n";
  return os.str();
}

}  // namespace st::cli
