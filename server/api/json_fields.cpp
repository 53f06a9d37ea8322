#include "server/api/json_fields.h"

#include <algorithm>
#include <cmath>

namespace st::server::api {

nlohmann::json ParseBody(const std::string& body) {
  if (body.empty()) throw ApiError(ErrorCode::kBadJson, "", "the body is empty");
  try {
    return nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw ApiError(ErrorCode::kBadJson, "", "at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range& e) {
    // 1e999 and the like: a number literal beyond double range, which would be infinite.
    throw ApiError(ErrorCode::kNotFinite, "", e.what());
  } catch (const nlohmann::json::exception& e) {
    throw ApiError(ErrorCode::kBadJson, "", e.what());
  }
}

double CheckedNumber(const nlohmann::json& v, const std::string& pointer, double min, double max) {
  if (!v.is_number()) throw ApiError(ErrorCode::kBadField, pointer, "expected a number");
  const double x = v.get<double>();
  // nlohmann parses 1e999 as infinity; a number that big is not finite for us either.
  if (!std::isfinite(x)) throw ApiError(ErrorCode::kNotFinite, pointer);
  if (x < min || x > max)
    throw ApiError(ErrorCode::kOutOfRange, pointer,
                   "must be within [" + nlohmann::json(min).dump() + ", " + nlohmann::json(max).dump() + "]");
  return x;
}

Fields::Fields(const nlohmann::json& obj, std::string pointer, std::vector<std::string> allowed)
    : obj_(obj), pointer_(std::move(pointer)) {
  if (!obj_.is_object()) throw ApiError(ErrorCode::kBadField, pointer_.empty() ? "/" : pointer_, "expected an object");
  for (const auto& [key, _] : obj_.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw ApiError(ErrorCode::kUnknownField, pointer_ + "/" + key);
}

bool Fields::has(const std::string& key) const { return obj_.contains(key) && !obj_.at(key).is_null(); }

const nlohmann::json& Fields::get(const std::string& key) const {
  if (!has(key)) throw ApiError(ErrorCode::kMissingField, pointer(key));
  return obj_.at(key);
}

std::string Fields::string(const std::string& key, std::size_t max_len) const {
  const auto& v = get(key);
  if (!v.is_string()) throw ApiError(ErrorCode::kBadField, pointer(key), "expected a string");
  const auto& s = v.get_ref<const std::string&>();
  if (s.empty() || s.size() > max_len)
    throw ApiError(ErrorCode::kOutOfRange, pointer(key), "length must be 1.." + std::to_string(max_len));
  return s;
}

std::optional<std::string> Fields::optional_string(const std::string& key, std::size_t max_len) const {
  if (!has(key)) return std::nullopt;
  return string(key, max_len);
}

double Fields::number(const std::string& key, double min, double max) const {
  return CheckedNumber(get(key), pointer(key), min, max);
}

std::optional<double> Fields::optional_number(const std::string& key, double min, double max) const {
  if (!has(key)) return std::nullopt;
  return number(key, min, max);
}

std::int64_t Fields::integer(const std::string& key, std::int64_t min, std::int64_t max) const {
  const auto& v = get(key);
  if (!v.is_number_integer()) throw ApiError(ErrorCode::kBadField, pointer(key), "expected an integer");
  // Unsigned values above int64 range are out of range, not wrapped.
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max))
    throw ApiError(ErrorCode::kOutOfRange, pointer(key));
  const auto x = v.get<std::int64_t>();
  if (x < min || x > max)
    throw ApiError(ErrorCode::kOutOfRange, pointer(key),
                   "must be within [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return x;
}

std::optional<std::int64_t> Fields::optional_integer(const std::string& key, std::int64_t min,
                                                     std::int64_t max) const {
  if (!has(key)) return std::nullopt;
  return integer(key, min, max);
}

std::vector<double> Fields::numbers(const std::string& key, std::size_t size, double min, double max) const {
  const auto& v = get(key);
  if (!v.is_array() || v.size() != size)
    throw ApiError(ErrorCode::kBadField, pointer(key), "expected an array of " + std::to_string(size) + " numbers");
  std::vector<double> out(size);
  for (std::size_t i = 0; i < size; ++i) out[i] = CheckedNumber(v[i], pointer(key) + "/" + std::to_string(i), min, max);
  return out;
}

const nlohmann::json& Fields::array(const std::string& key, std::size_t max_size) const {
  const auto& v = get(key);
  if (!v.is_array()) throw ApiError(ErrorCode::kBadField, pointer(key), "expected an array");
  if (v.size() > max_size)
    throw ApiError(ErrorCode::kOutOfRange, pointer(key), "at most " + std::to_string(max_size) + " items");
  return v;
}

const nlohmann::json& Fields::object(const std::string& key) const {
  const auto& v = get(key);
  if (!v.is_object()) throw ApiError(ErrorCode::kBadField, pointer(key), "expected an object");
  return v;
}

}  // namespace st::server::api
