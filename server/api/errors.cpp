#include "server/api/errors.h"

#include <nlohmann/json.hpp>

namespace st::server::api {

namespace {
const ErrorInfo kTable[] = {
#define ST_X(name, status, code, message) {status, code, message},
    ST_API_ERRORS(ST_X)
#undef ST_X
};
}  // namespace

const ErrorInfo& Info(ErrorCode code) { return kTable[static_cast<int>(code)]; }

ApiError::ApiError(ErrorCode code, std::string field, std::string detail)
    : std::runtime_error(detail.empty() ? std::string(Info(code).message)
                                        : std::string(Info(code).message) + ": " + detail),
      code_(code),
      field_(std::move(field)) {}

std::string ApiError::body() const {
  nlohmann::json e = {{"code", Info(code_).code}, {"message", what()}};
  if (!field_.empty()) e["field"] = field_;
  return nlohmann::json{{"error", e}}.dump();
}

}  // namespace st::server::api
