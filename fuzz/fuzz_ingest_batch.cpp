// The body of POST /api/v1/sessions/{id}/samples: ParseBody (every JSON route's first step) and the
// ingest batch parser behind it.
#include "server/api/errors.h"
#include "server/api/json_fields.h"
#include "server/ingest/batch_parser.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string raw = st::fuzz::Text(data, size);
  try {
    const auto body = st::server::api::ParseBody(raw);
    const auto batch = st::server::ingest::ParseIngestBatch(body, raw, 1);
    if (batch.port.empty() || batch.body_sha256.size() != 64) __builtin_trap();  // accepted means complete
  } catch (const st::server::api::ApiError&) {
  }
  return 0;
}
