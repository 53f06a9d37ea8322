// Strict readers of JSON request bodies: every field typed, finite and in range, unknown fields refused,
// each failure an ApiError naming the field (as a JSON pointer such as "/samples/3/tip_mm/1").
// Thread-safety: a Fields object is confined to its request's thread.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/api/errors.h"

namespace st::server::api {

// Parses a body; throws kBadJson. NaN and Infinity literals are not JSON and are refused here too.
nlohmann::json ParseBody(const std::string& body);

class Fields {
 public:
  // obj must be a JSON object (else kBadField at `pointer`); allowed lists every field the route takes.
  Fields(const nlohmann::json& obj, std::string pointer, std::vector<std::string> allowed);

  bool has(const std::string& key) const;
  std::string string(const std::string& key, std::size_t max_len = 200) const;
  std::optional<std::string> optional_string(const std::string& key, std::size_t max_len = 200) const;
  double number(const std::string& key, double min, double max) const;
  std::optional<double> optional_number(const std::string& key, double min, double max) const;
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max) const;
  std::optional<std::int64_t> optional_integer(const std::string& key, std::int64_t min, std::int64_t max) const;
  // A fixed-size array of numbers, each within [min, max].
  std::vector<double> numbers(const std::string& key, std::size_t size, double min, double max) const;
  const nlohmann::json& array(const std::string& key, std::size_t max_size) const;
  const nlohmann::json& object(const std::string& key) const;
  std::string pointer(const std::string& key) const { return pointer_ + "/" + key; }

 private:
  const nlohmann::json& get(const std::string& key) const;  // kMissingField when absent
  const nlohmann::json& obj_;
  std::string pointer_;
};

// Checks a JSON number: finite (kNotFinite) and within [min, max] (kOutOfRange).
double CheckedNumber(const nlohmann::json& v, const std::string& pointer, double min, double max);

}  // namespace st::server::api
