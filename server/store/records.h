// The rows the store reads and writes, as plain values shared by the store, the API and the ingest path.
// Thread-safety: plain values.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytics/samples/instrument_sample.h"

namespace st::server::store {

using Id = std::int64_t;

struct Room {
  Id id = 0;
  std::string name;
  std::string created_at;
};

struct Port {
  Id id = 0;
  Id room_id = 0;
  std::string name;
  std::string rig_json = "{}";
};

struct Instrument {
  Id id = 0;
  std::string code, name, type;
  double marker_radius_mm = 0, marker_to_tip_mm = 0, shaft_diameter_mm = 0;
};

struct ProcedureType {
  Id id = 0;
  std::string name;
  double expected_duration_s = 0;
};

struct Trainee {
  Id id = 0;
  Id person_id = 0;
  std::string name;
  std::string level = "novice";
};

enum class SessionState { kCreated, kRunning, kStopped };
const char* ToString(SessionState s);

struct Session {
  Id id = 0;
  std::string kind;  // 'procedure' | 'training'
  Id room_id = 0;
  std::optional<Id> procedure_type_id;
  std::optional<std::string> task;
  std::optional<Id> trainee_id;
  SessionState state = SessionState::kCreated;
  std::string created_at;
  std::optional<std::string> started_at, stopped_at;
};

struct SessionFilter {
  std::optional<Id> room_id, trainee_id;
  std::optional<std::string> kind;
  std::optional<SessionState> state;
  Id after_id = 0;  // keyset paging: sessions with id > after_id, in id order
  int limit = 50;
};

struct AuditEntry {
  Id id = 0;
  std::string at;
  std::optional<Id> token_id;
  std::string role, action, target;
  int status = 0;
  std::string detail_json = "{}";
};

// room_from_camera of one port at one time (DESIGN.md's batch "poses").
struct TrocarPose {
  std::int64_t t_us = 0;
  double position_mm[3] = {0, 0, 0};
  double quaternion_wxyz[4] = {1, 0, 0, 0};
  double rms_px = 0;
};

// One edge-device batch after validation; the idempotency key is (session_id, port, seq).
struct IngestBatch {
  Id session_id = 0;
  std::string port;
  std::int64_t seq = 0;
  std::string body_sha256;  // of the canonical batch content, to tell a replay from a conflict
  std::vector<TrocarPose> poses;
  std::vector<analytics::InstrumentSample> samples;
  // Written in the same transaction when the batch commits, so that an acknowledged batch and its
  // audit entry are durable together (and a replay audits nothing).
  std::optional<AuditEntry> audit;
};

enum class BatchOutcome {
  kCommitted,   // new batch, durable now
  kDuplicate,   // the same batch was committed before; nothing written
  kConflict,    // the same (session, port, seq) was committed with different content; nothing written
  kNotRunning,  // the session is not running; nothing written
};

struct Event {
  Id id = 0;
  Id session_id = 0;
  std::int64_t t_us = 0;
  std::string port;
  std::string kind;  // 'insert', 'remove', 'phase', 'gap', ...
  std::string code;
  std::string detail_json = "{}";
};

struct Alert {
  Id id = 0;
  Id session_id = 0;
  std::int64_t t_us = 0;
  std::string port;
  std::string rule;
  double value = 0;
  std::string detail_json = "{}";
};

// Final analysis stored when a session stops.
struct SessionResult {
  std::string metrics_json, score_json, timeline_json;
  std::optional<double> score;
  std::string computed_at;
};

struct TokenRecord {
  Id id = 0;
  std::string sha256_hex;
  std::string role;
  std::optional<Id> trainee_id;
  std::string label;
  std::string created_at;
  std::optional<std::string> revoked_at;
};


struct Job {
  Id id = 0;
  std::string kind;
  std::string state = "queued";  // queued | running | done | failed
  double progress = 0;
  std::optional<Id> session_id;
  std::string detail_json = "{}";
  std::string error;
  std::string created_at, updated_at;
};

// The current UTC time as ISO-8601 with milliseconds ("2026-12-13T14:08:10.123Z").
std::string NowIso8601();

}  // namespace st::server::store
