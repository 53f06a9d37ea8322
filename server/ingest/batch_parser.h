// Validation of an edge device's ingest batch (DESIGN.md, "HTTP API"): every field typed, finite and in
// range, before anything touches the store. The batch's content hash tells a replay (same content) from
// a sequence conflict (same port and seq, other content).
// Thread-safety: pure function.
#pragma once
#include <nlohmann/json.hpp>

#include "server/store/records.h"

namespace st::server::ingest {

struct BatchLimits {
  std::size_t max_poses = 20000;    // per batch; 20000 is 10 min of poses of one port at 30 Hz
  std::size_t max_samples = 20000;  // per batch
  double max_t_s = 48 * 3600.0;     // a session longer than two days is a mistake
  double max_abs_mm = 100000.0;     // 100 m: anything farther is not in an operating room
};

// Throws api::ApiError naming the field. body is the parsed JSON document, raw_body its text: a replay
// is a byte-identical resend (what a device does when an acknowledgement was lost), so the content hash
// is of the raw text; hashing it costs a tenth of re-serialising the document.
store::IngestBatch ParseIngestBatch(const nlohmann::json& body, std::string_view raw_body, store::Id session_id,
                                    const BatchLimits& limits = {});

// True when code is "" or "c0+c1" with palette colours in palette order (half 0 the lower index).
bool IsValidInstrumentCode(const std::string& code);

}  // namespace st::server::ingest
