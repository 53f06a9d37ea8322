// Every error the API can return, with its HTTP status, in one table (DESIGN.md, "Errors"). A handler
// throws ApiError; the router turns it into {"error": {"code", "message", "field"}} with the status.
// Thread-safety: immutable table and plain values.
#pragma once
#include <stdexcept>
#include <string>

namespace st::server::api {

#define ST_API_ERRORS(X)                                                                          \
  X(kBadJson, 400, "bad_json", "the body is not valid JSON")                                       \
  X(kBadField, 400, "bad_field", "a field has a wrong type or value")                              \
  X(kMissingField, 400, "missing_field", "a required field is missing")                            \
  X(kUnknownField, 400, "unknown_field", "the body has a field this route does not take")          \
  X(kNotFinite, 400, "not_finite", "a number is NaN or infinite")                                  \
  X(kOutOfRange, 400, "out_of_range", "a number is outside its allowed range")                     \
  X(kBadQuery, 400, "bad_query", "a query parameter has a wrong value")                            \
  X(kUnauthorized, 401, "unauthorized", "missing, unknown or revoked token")                       \
  X(kForbidden, 403, "forbidden", "this role may not do that")                                     \
  X(kNotFound, 404, "not_found", "no such resource")                                               \
  X(kUnknownReference, 422, "unknown_reference", "the body names a resource that does not exist") \
  X(kMethodNotAllowed, 405, "method_not_allowed", "the route does not take this method")          \
  X(kConflict, 409, "conflict", "the resource already exists")                                     \
  X(kBadState, 409, "bad_state", "the session is not in a state that allows this")                 \
  X(kDuplicateBatch, 409, "duplicate_batch",                                                       \
    "this batch was committed before; nothing was written (safe to treat as acknowledged)")       \
  X(kSeqConflict, 409, "seq_conflict", "this port and seq were committed with different content") \
  X(kTooManyRequests, 429, "too_many_requests",                                                   \
    "too many failed authentications from this address; retry after the Retry-After seconds")     \
  X(kTooLarge, 413, "too_large", "the body is over the limit")                                     \
  X(kUnsupportedMedia, 415, "unsupported_media_type", "the body must be application/json")        \
  X(kNotReady, 409, "not_ready", "the result is not computed yet (the session has not stopped)")  \
  X(kNotImplemented, 501, "not_implemented", "this format is not available in this build")          \
  X(kStorageFull, 507, "storage_full",                                                              \
    "the database disk is full; nothing of this request was written (retry once space is freed)") \
  X(kInternal, 500, "internal", "the server failed; the request may not have been applied")       \
  X(kUnavailable, 503, "unavailable", "the server is shutting down")

enum class ErrorCode {
#define ST_X(name, status, code, message) name,
  ST_API_ERRORS(ST_X)
#undef ST_X
};

struct ErrorInfo {
  int status;
  const char* code;
  const char* message;
};

const ErrorInfo& Info(ErrorCode code);

// A request the API refuses. detail (optional) is appended to the catalogue message; field names the
// offending JSON pointer or parameter.
class ApiError : public std::runtime_error {
 public:
  ApiError(ErrorCode code, std::string field = "", std::string detail = "");
  ErrorCode code() const { return code_; }
  const std::string& field() const { return field_; }
  int status() const { return Info(code_).status; }
  std::string body() const;  // the JSON error document

 private:
  ErrorCode code_;
  std::string field_;
};

}  // namespace st::server::api
