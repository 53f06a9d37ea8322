// The service's storage behind one interface (DESIGN.md, "Storage"), so that a PostgreSQL backend can
// follow SQLite; tests/server/store_contract_test.cpp is the contract every backend passes.
//
// Durability: every write method returns only after its transaction is committed with the backend's
// full durability (SQLite: WAL, synchronous=FULL); a value returned from a write is on disk.
// Failures of the backend itself throw StoreError; a write that breaks a rule of the data (unknown
// room, duplicate name) throws std::invalid_argument and writes nothing.
// Thread-safety: a Store is thread-safe; all methods may be called from any number of threads.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/store/records.h"

namespace st::server::store {

class Store {
 public:
  virtual ~Store() = default;

  // Catalog.
  virtual Id create_room(const std::string& name) = 0;
  virtual std::vector<Room> list_rooms() = 0;
  virtual std::optional<Room> get_room(Id id) = 0;
  virtual Id create_port(Id room_id, const std::string& name, const std::string& rig_json) = 0;
  virtual std::vector<Port> list_ports(Id room_id) = 0;
  virtual Id upsert_instrument(const Instrument& instrument) = 0;  // by code
  virtual std::vector<Instrument> list_instruments() = 0;
  virtual Id create_procedure_type(const std::string& name, double expected_duration_s) = 0;
  virtual std::vector<ProcedureType> list_procedure_types() = 0;
  virtual std::optional<ProcedureType> get_procedure_type(Id id) = 0;
  virtual Id create_trainee(const std::string& name, const std::string& level) = 0;
  virtual std::vector<Trainee> list_trainees() = 0;
  virtual std::optional<Trainee> get_trainee(Id id) = 0;

  // Sessions.
  virtual Id create_session(const Session& session) = 0;  // id, state and times are assigned
  virtual std::optional<Session> get_session(Id id) = 0;
  virtual std::vector<Session> list_sessions(const SessionFilter& filter) = 0;
  // Moves created -> running or running -> stopped; false when the session is not in `from`.
  virtual bool transition_session(Id id, SessionState from, SessionState to) = 0;

  // Ingest: all of one batch or nothing, and the idempotency record with it.
  virtual BatchOutcome commit_batch(const IngestBatch& batch) = 0;
  // Several batches in one durable commit (group commit); outcomes in the same order.
  virtual std::vector<BatchOutcome> commit_batches(const std::vector<IngestBatch>& batches) = 0;
  virtual std::vector<analytics::InstrumentSample> read_samples(Id session_id) = 0;
  virtual std::vector<TrocarPose> read_poses(Id session_id, const std::string& port) = 0;
  virtual std::int64_t count_samples(Id session_id) = 0;

  // Analysis.
  virtual void add_events(const std::vector<Event>& events) = 0;
  virtual std::vector<Event> list_events(Id session_id) = 0;
  virtual void add_alerts(const std::vector<Alert>& alerts) = 0;
  virtual std::vector<Alert> list_alerts(Id session_id) = 0;
  virtual void put_result(Id session_id, const SessionResult& result) = 0;
  virtual std::optional<SessionResult> get_result(Id session_id) = 0;

  // Auth and audit.
  virtual Id create_token(const TokenRecord& token) = 0;
  virtual std::optional<TokenRecord> find_token(const std::string& sha256_hex) = 0;
  virtual std::vector<TokenRecord> list_tokens() = 0;
  virtual bool revoke_token(Id id) = 0;  // false when absent or already revoked
  virtual void append_audit(const AuditEntry& entry) = 0;
  virtual std::vector<AuditEntry> list_audit(Id after_id, int limit) = 0;

  // Jobs.
  virtual Id create_job(const Job& job) = 0;
  virtual void update_job(Id id, const std::string& state, double progress, const std::string& error) = 0;
  virtual std::optional<Job> get_job(Id id) = 0;
  virtual std::vector<Job> list_jobs() = 0;

  // Row counts of every table, for tests that check a rejected request left the store unchanged.
  virtual std::map<std::string, std::int64_t> table_counts() = 0;
};

// Opens the SQLite store at path (":memory:" for a private in-memory store), applying migrations.
std::unique_ptr<Store> OpenSqliteStore(const std::string& path);

}  // namespace st::server::store
