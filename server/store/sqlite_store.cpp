// The SQLite Store: one writer thread (writer.h) for every write, read-only connections from a pool for
// reads on the caller's thread. A private in-memory database has a single connection, so there reads
// go through the writer too.
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <stdexcept>

#include "server/store/store.h"
#include "server/store/writer.h"

namespace st::server::store {

const char* ToString(SessionState s) {
  switch (s) {
    case SessionState::kCreated: return "created";
    case SessionState::kRunning: return "running";
    case SessionState::kStopped: return "stopped";
  }
  return "created";
}

namespace {

SessionState ParseState(const std::string& s) {
  if (s == "running") return SessionState::kRunning;
  if (s == "stopped") return SessionState::kStopped;
  return SessionState::kCreated;
}

// Turns constraint failures into the contract's std::invalid_argument (nothing written).
template <class F>
auto Guard(const std::string& what, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const StoreError& e) {
    if (e.is_constraint()) throw std::invalid_argument(what + ": " + e.what());
    throw;
  }
}

Session ReadSession(Statement& s) {
  Session out;
  out.id = s.integer(0);
  out.kind = s.text(1);
  out.room_id = s.integer(2);
  out.procedure_type_id = s.optional_integer(3);
  out.task = s.optional_text(4);
  out.trainee_id = s.optional_integer(5);
  out.state = ParseState(s.text(6));
  out.created_at = s.text(7);
  out.started_at = s.optional_text(8);
  out.stopped_at = s.optional_text(9);
  return out;
}

constexpr const char* kSessionColumns =
    "id, kind, room_id, procedure_type_id, task, trainee_id, state, created_at, started_at, stopped_at";

TokenRecord ReadToken(Statement& s) {
  TokenRecord t;
  t.id = s.integer(0);
  t.sha256_hex = s.text(1);
  t.role = s.text(2);
  t.trainee_id = s.optional_integer(3);
  t.label = s.text(4);
  t.created_at = s.text(5);
  t.revoked_at = s.optional_text(6);
  return t;
}

Job ReadJob(Statement& s) {
  Job j;
  j.id = s.integer(0);
  j.kind = s.text(1);
  j.state = s.text(2);
  j.progress = s.real(3);
  j.session_id = s.optional_integer(4);
  j.detail_json = s.text(5);
  j.error = s.text(6);
  j.created_at = s.text(7);
  j.updated_at = s.text(8);
  return j;
}

const char* const kTables[] = {"room",         "port",           "instrument",      "person",       "trainee",
                               "procedure_type", "session",      "ingest_batch",    "trocar_pose",  "instrument_sample",
                               "event",        "alert",          "session_metrics", "session_score", "session_timeline",
                               "api_token",    "audit_log",      "job"};

// Applies one batch on the writer connection, inside the caller's savepoint.
BatchOutcome ApplyBatch(Db& db, const IngestBatch& b) {
  Statement& state = db.prepare("SELECT state FROM session WHERE id = ?");
  state.bind(b.session_id);
  const bool running = state.step() && state.text(0) == "running";
  state.run();
  Statement& seen = db.prepare("SELECT body_sha256 FROM ingest_batch WHERE session_id = ? AND port = ? AND seq = ?");
  seen.bind(b.session_id, b.port, b.seq);
  if (seen.step()) {
    const bool same = seen.text(0) == b.body_sha256;
    seen.run();
    return same ? BatchOutcome::kDuplicate : BatchOutcome::kConflict;
  }
  if (!running) return BatchOutcome::kNotRunning;
  db.prepare("INSERT INTO ingest_batch (session_id, port, seq, body_sha256, poses, samples, committed_at) "
             "VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind(b.session_id, b.port, b.seq, b.body_sha256, static_cast<std::int64_t>(b.poses.size()),
            static_cast<std::int64_t>(b.samples.size()), NowIso8601())
      .run();
  Statement& pose = db.prepare(
      "INSERT INTO trocar_pose (session_id, port, t_us, x_mm, y_mm, z_mm, qw, qx, qy, qz, rms_px) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const TrocarPose& p : b.poses) {
    pose.bind(b.session_id, b.port, p.t_us, p.position_mm[0], p.position_mm[1], p.position_mm[2],
              p.quaternion_wxyz[0], p.quaternion_wxyz[1], p.quaternion_wxyz[2], p.quaternion_wxyz[3], p.rms_px)
        .run();
  }
  Statement& sample = db.prepare(
      "INSERT INTO instrument_sample (session_id, port, t_us, code, insertion_mm, tilt_deg, roll_deg, "
      "tip_x_mm, tip_y_mm, tip_z_mm, confidence) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const analytics::InstrumentSample& s : b.samples) {
    sample.bind(b.session_id, b.port, s.t_us, s.code, s.insertion_mm, s.tilt_deg, s.roll_deg, s.tip_in_room_mm.x(),
                s.tip_in_room_mm.y(), s.tip_in_room_mm.z(), s.confidence)
        .run();
  }
  if (b.audit) {
    const AuditEntry& a = *b.audit;
    db.prepare("INSERT INTO audit_log (at, token_id, role, action, target, status, detail_json) VALUES (?, ?, ?, ?, ?, ?, ?)")
        .bind(NowIso8601(), a.token_id, a.role, a.action, a.target, a.status, a.detail_json)
        .run();
  }
  return BatchOutcome::kCommitted;
}

class SqliteStore final : public Store {
 public:
  explicit SqliteStore(const std::string& path) : path_(path), memory_(path == ":memory:") {
    auto db = std::make_unique<Db>(path);
    ApplyMigrations(*db);
    writer_ = std::make_unique<Writer>(std::move(db));
  }

  template <class F>
  auto write(const std::string& what, F f) -> std::invoke_result_t<F, Db&> {
    return Guard(what, [&] { return writer_->run(f); });
  }

  template <class F>
  auto read(F f) -> std::invoke_result_t<F, Db&> {
    if (memory_) return writer_->run(f);
    std::unique_ptr<Db> db;
    {
      std::lock_guard lock(pool_mutex_);
      if (!pool_.empty()) {
        db = std::move(pool_.back());
        pool_.pop_back();
      }
    }
    if (!db) db = std::make_unique<Db>(path_, /*read_only=*/true);
    struct Return {
      SqliteStore* self;
      std::unique_ptr<Db>& db;
      ~Return() {
        std::lock_guard lock(self->pool_mutex_);
        self->pool_.push_back(std::move(db));
      }
    } give_back{this, db};
    return f(*db);
  }


  Id create_room(const std::string& name) override {
    return write("room '" + name + "'", [=](Db& db) {
      db.prepare("INSERT INTO room (name, created_at) VALUES (?, ?)").bind(name, NowIso8601()).run();
      return db.last_insert_rowid();
    });
  }
  std::vector<Room> list_rooms() override {
    return read([](Db& db) {
      std::vector<Room> out;
      Statement& s = db.prepare("SELECT id, name, created_at FROM room ORDER BY id");
      s.bind();
      while (s.step()) out.push_back({s.integer(0), s.text(1), s.text(2)});
      return out;
    });
  }
  std::optional<Room> get_room(Id id) override {
    return read([=](Db& db) -> std::optional<Room> {
      Statement& s = db.prepare("SELECT id, name, created_at FROM room WHERE id = ?");
      s.bind(id);
      std::optional<Room> out;
      if (s.step()) out = Room{s.integer(0), s.text(1), s.text(2)};
      s.run();
      return out;
    });
  }
  Id create_port(Id room_id, const std::string& name, const std::string& rig_json) override {
    return write("port '" + name + "'", [=](Db& db) {
      db.prepare("INSERT INTO port (room_id, name, rig_json) VALUES (?, ?, ?)").bind(room_id, name, rig_json).run();
      return db.last_insert_rowid();
    });
  }
  std::vector<Port> list_ports(Id room_id) override {
    return read([=](Db& db) {
      std::vector<Port> out;
      Statement& s = db.prepare("SELECT id, room_id, name, rig_json FROM port WHERE room_id = ? ORDER BY name");
      s.bind(room_id);
      while (s.step()) out.push_back({s.integer(0), s.integer(1), s.text(2), s.text(3)});
      return out;
    });
  }
  Id upsert_instrument(const Instrument& i) override {
    return write("instrument '" + i.code + "'", [=](Db& db) {
      db.prepare(
            "INSERT INTO instrument (code, name, type, marker_radius_mm, marker_to_tip_mm, shaft_diameter_mm) "
            "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (code) DO UPDATE SET name = excluded.name, type = excluded.type, "
            "marker_radius_mm = excluded.marker_radius_mm, marker_to_tip_mm = excluded.marker_to_tip_mm, "
            "shaft_diameter_mm = excluded.shaft_diameter_mm")
          .bind(i.code, i.name, i.type, i.marker_radius_mm, i.marker_to_tip_mm, i.shaft_diameter_mm)
          .run();
      Statement& s = db.prepare("SELECT id FROM instrument WHERE code = ?");
      s.bind(i.code);
      s.step();
      const Id id = s.integer(0);
      s.run();
      return id;
    });
  }
  std::vector<Instrument> list_instruments() override {
    return read([](Db& db) {
      std::vector<Instrument> out;
      Statement& s = db.prepare(
          "SELECT id, code, name, type, marker_radius_mm, marker_to_tip_mm, shaft_diameter_mm FROM instrument "
          "ORDER BY code");
      s.bind();
      while (s.step()) out.push_back({s.integer(0), s.text(1), s.text(2), s.text(3), s.real(4), s.real(5), s.real(6)});
      return out;
    });
  }
  Id create_procedure_type(const std::string& name, double expected_duration_s) override {
    return write("procedure type '" + name + "'", [=](Db& db) {
      db.prepare("INSERT INTO procedure_type (name, expected_duration_s) VALUES (?, ?)")
          .bind(name, expected_duration_s)
          .run();
      return db.last_insert_rowid();
    });
  }
  std::vector<ProcedureType> list_procedure_types() override {
    return read([](Db& db) {
      std::vector<ProcedureType> out;
      Statement& s = db.prepare("SELECT id, name, expected_duration_s FROM procedure_type ORDER BY id");
      s.bind();
      while (s.step()) out.push_back({s.integer(0), s.text(1), s.real(2)});
      return out;
    });
  }
  std::optional<ProcedureType> get_procedure_type(Id id) override {
    return read([=](Db& db) -> std::optional<ProcedureType> {
      Statement& s = db.prepare("SELECT id, name, expected_duration_s FROM procedure_type WHERE id = ?");
      s.bind(id);
      std::optional<ProcedureType> out;
      if (s.step()) out = ProcedureType{s.integer(0), s.text(1), s.real(2)};
      s.run();
      return out;
    });
  }
  Id create_trainee(const std::string& name, const std::string& level) override {
    return write("trainee '" + name + "'", [=](Db& db) {
      db.prepare("INSERT INTO person (name, role, created_at) VALUES (?, 'trainee', ?)").bind(name, NowIso8601()).run();
      const Id person = db.last_insert_rowid();
      db.prepare("INSERT INTO trainee (person_id, level) VALUES (?, ?)").bind(person, level).run();
      return db.last_insert_rowid();
    });
  }
  std::vector<Trainee> list_trainees() override {
    return read([](Db& db) {
      std::vector<Trainee> out;
      Statement& s = db.prepare(
          "SELECT t.id, t.person_id, p.name, t.level FROM trainee t JOIN person p ON p.id = t.person_id ORDER BY t.id");
      s.bind();
      while (s.step()) out.push_back({s.integer(0), s.integer(1), s.text(2), s.text(3)});
      return out;
    });
  }
  std::optional<Trainee> get_trainee(Id id) override {
    return read([=](Db& db) -> std::optional<Trainee> {
      Statement& s = db.prepare(
          "SELECT t.id, t.person_id, p.name, t.level FROM trainee t JOIN person p ON p.id = t.person_id WHERE t.id = ?");
      s.bind(id);
      std::optional<Trainee> out;
      if (s.step()) out = Trainee{s.integer(0), s.integer(1), s.text(2), s.text(3)};
      s.run();
      return out;
    });
  }

  Id create_session(const Session& x) override {
    return write("session", [=](Db& db) {
      db.prepare(
            "INSERT INTO session (kind, room_id, procedure_type_id, task, trainee_id, state, created_at) "
            "VALUES (?, ?, ?, ?, ?, 'created', ?)")
          .bind(x.kind, x.room_id, x.procedure_type_id, x.task, x.trainee_id, NowIso8601())
          .run();
      return db.last_insert_rowid();
    });
  }
  std::optional<Session> get_session(Id id) override {
    return read([=](Db& db) -> std::optional<Session> {
      Statement& s = db.prepare(std::string("SELECT ") + kSessionColumns + " FROM session WHERE id = ?");
      s.bind(id);
      std::optional<Session> out;
      if (s.step()) out = ReadSession(s);
      s.run();
      return out;
    });
  }
  std::vector<Session> list_sessions(const SessionFilter& f) override {
    if (f.limit < 1 || f.limit > 1000) throw std::invalid_argument("session page size must be 1..1000");
    return read([=](Db& db) {
      // One statement for every filter combination: an absent filter binds NULL and matches all.
      Statement& s = db.prepare(std::string("SELECT ") + kSessionColumns +
                                " FROM session WHERE id > ?1 AND (?2 IS NULL OR room_id = ?2) AND "
                                "(?3 IS NULL OR trainee_id = ?3) AND (?4 IS NULL OR kind = ?4) AND "
                                "(?5 IS NULL OR state = ?5) ORDER BY id LIMIT ?6");
      std::optional<std::string> state;
      if (f.state) state = ToString(*f.state);
      s.bind(f.after_id, f.room_id, f.trainee_id, f.kind, state, static_cast<std::int64_t>(f.limit));
      std::vector<Session> out;
      while (s.step()) out.push_back(ReadSession(s));
      return out;
    });
  }
  bool transition_session(Id id, SessionState from, SessionState to) override {
    return write("session state", [=](Db& db) {
      const char* column = to == SessionState::kRunning ? "started_at" : "stopped_at";
      db.prepare(std::string("UPDATE session SET state = ?, ") + column + " = ? WHERE id = ? AND state = ?")
          .bind(ToString(to), NowIso8601(), id, ToString(from))
          .run();
      return db.changes() == 1;
    });
  }

  BatchOutcome commit_batch(const IngestBatch& batch) override {
    return write("batch", [&batch](Db& db) { return ApplyBatch(db, batch); });
  }
  std::vector<BatchOutcome> commit_batches(const std::vector<IngestBatch>& batches) override {
    return write("batches", [&batches](Db& db) {
      std::vector<BatchOutcome> out;
      out.reserve(batches.size());
      for (const auto& b : batches) out.push_back(ApplyBatch(db, b));
      return out;
    });
  }
  std::vector<analytics::InstrumentSample> read_samples(Id session_id) override {
    return read([=](Db& db) {
      std::vector<analytics::InstrumentSample> out;
      Statement& s = db.prepare(
          "SELECT port, t_us, code, insertion_mm, tilt_deg, roll_deg, tip_x_mm, tip_y_mm, tip_z_mm, confidence "
          "FROM instrument_sample WHERE session_id = ? ORDER BY t_us, port");
      s.bind(session_id);
      while (s.step()) {
        analytics::InstrumentSample x;
        x.port = s.text(0);
        x.t_us = s.integer(1);
        x.code = s.text(2);
        x.insertion_mm = s.real_or_nan(3);
        x.tilt_deg = s.real_or_nan(4);
        x.roll_deg = s.real_or_nan(5);
        x.tip_in_room_mm = {s.real_or_nan(6), s.real_or_nan(7), s.real_or_nan(8)};
        x.confidence = s.real(9);
        out.push_back(std::move(x));
      }
      return out;
    });
  }
  std::vector<TrocarPose> read_poses(Id session_id, const std::string& port) override {
    return read([=](Db& db) {
      std::vector<TrocarPose> out;
      Statement& s = db.prepare(
          "SELECT t_us, x_mm, y_mm, z_mm, qw, qx, qy, qz, rms_px FROM trocar_pose WHERE session_id = ? AND port = ? "
          "ORDER BY t_us");
      s.bind(session_id, port);
      while (s.step()) {
        TrocarPose p;
        p.t_us = s.integer(0);
        for (int k = 0; k < 3; ++k) p.position_mm[k] = s.real(1 + k);
        for (int k = 0; k < 4; ++k) p.quaternion_wxyz[k] = s.real(4 + k);
        p.rms_px = s.real_or_nan(8);
        out.push_back(p);
      }
      return out;
    });
  }
  std::int64_t count_samples(Id session_id) override {
    return read([=](Db& db) {
      Statement& s = db.prepare("SELECT COALESCE(SUM(samples), 0) FROM ingest_batch WHERE session_id = ?");
      s.bind(session_id);
      s.step();
      const std::int64_t n = s.integer(0);
      s.run();
      return n;
    });
  }

  void add_events(const std::vector<Event>& events) override {
    write("events", [&events](Db& db) {
      Statement& s =
          db.prepare("INSERT INTO event (session_id, t_us, port, kind, code, detail_json) VALUES (?, ?, ?, ?, ?, ?)");
      for (const Event& e : events) s.bind(e.session_id, e.t_us, e.port, e.kind, e.code, e.detail_json).run();
      return 0;
    });
  }
  std::vector<Event> list_events(Id session_id) override {
    return read([=](Db& db) {
      std::vector<Event> out;
      Statement& s = db.prepare(
          "SELECT id, session_id, t_us, port, kind, code, detail_json FROM event WHERE session_id = ? ORDER BY t_us, id");
      s.bind(session_id);
      while (s.step())
        out.push_back({s.integer(0), s.integer(1), s.integer(2), s.text(3), s.text(4), s.text(5), s.text(6)});
      return out;
    });
  }
  void add_alerts(const std::vector<Alert>& alerts) override {
    write("alerts", [&alerts](Db& db) {
      Statement& s =
          db.prepare("INSERT INTO alert (session_id, t_us, port, rule, value, detail_json) VALUES (?, ?, ?, ?, ?, ?)");
      for (const Alert& a : alerts) s.bind(a.session_id, a.t_us, a.port, a.rule, a.value, a.detail_json).run();
      return 0;
    });
  }
  std::vector<Alert> list_alerts(Id session_id) override {
    return read([=](Db& db) {
      std::vector<Alert> out;
      Statement& s = db.prepare(
          "SELECT id, session_id, t_us, port, rule, value, detail_json FROM alert WHERE session_id = ? ORDER BY t_us, id");
      s.bind(session_id);
      while (s.step())
        out.push_back({s.integer(0), s.integer(1), s.integer(2), s.text(3), s.text(4), s.real_or_nan(5), s.text(6)});
      return out;
    });
  }
  void put_result(Id session_id, const SessionResult& r) override {
    write("session result", [=](Db& db) {
      const std::string now = NowIso8601();
      db.prepare("INSERT OR REPLACE INTO session_metrics (session_id, metrics_json, computed_at) VALUES (?, ?, ?)")
          .bind(session_id, r.metrics_json, now)
          .run();
      db.prepare("INSERT OR REPLACE INTO session_score (session_id, score, score_json, computed_at) VALUES (?, ?, ?, ?)")
          .bind(session_id, r.score, r.score_json, now)
          .run();
      db.prepare("INSERT OR REPLACE INTO session_timeline (session_id, timeline_json, computed_at) VALUES (?, ?, ?)")
          .bind(session_id, r.timeline_json, now)
          .run();
      return 0;
    });
  }
  std::optional<SessionResult> get_result(Id session_id) override {
    return read([=](Db& db) -> std::optional<SessionResult> {
      Statement& s = db.prepare(
          "SELECT m.metrics_json, s.score_json, t.timeline_json, s.score, m.computed_at FROM session_metrics m "
          "JOIN session_score s ON s.session_id = m.session_id JOIN session_timeline t ON t.session_id = m.session_id "
          "WHERE m.session_id = ?");
      s.bind(session_id);
      std::optional<SessionResult> out;
      if (s.step()) {
        SessionResult r;
        r.metrics_json = s.text(0);
        r.score_json = s.text(1);
        r.timeline_json = s.text(2);
        if (!s.is_null(3)) r.score = s.real(3);
        r.computed_at = s.text(4);
        out = std::move(r);
      }
      s.run();
      return out;
    });
  }

  Id create_token(const TokenRecord& t) override {
    return write("token", [=](Db& db) {
      db.prepare("INSERT INTO api_token (sha256, role, trainee_id, label, created_at) VALUES (?, ?, ?, ?, ?)")
          .bind(t.sha256_hex, t.role, t.trainee_id, t.label, NowIso8601())
          .run();
      return db.last_insert_rowid();
    });
  }
  std::optional<TokenRecord> find_token(const std::string& sha256_hex) override {
    return read([=](Db& db) -> std::optional<TokenRecord> {
      Statement& s = db.prepare(
          "SELECT id, sha256, role, trainee_id, label, created_at, revoked_at FROM api_token WHERE sha256 = ?");
      s.bind(sha256_hex);
      std::optional<TokenRecord> out;
      if (s.step()) out = ReadToken(s);
      s.run();
      return out;
    });
  }
  std::vector<TokenRecord> list_tokens() override {
    return read([](Db& db) {
      std::vector<TokenRecord> out;
      Statement& s =
          db.prepare("SELECT id, sha256, role, trainee_id, label, created_at, revoked_at FROM api_token ORDER BY id");
      s.bind();
      while (s.step()) out.push_back(ReadToken(s));
      return out;
    });
  }
  bool revoke_token(Id id) override {
    return write("token", [=](Db& db) {
      db.prepare("UPDATE api_token SET revoked_at = ? WHERE id = ? AND revoked_at IS NULL").bind(NowIso8601(), id).run();
      return db.changes() == 1;
    });
  }
  void append_audit(const AuditEntry& a) override {
    write("audit", [=](Db& db) {
      db.prepare(
            "INSERT INTO audit_log (at, token_id, role, action, target, status, detail_json) VALUES (?, ?, ?, ?, ?, ?, ?)")
          .bind(NowIso8601(), a.token_id, a.role, a.action, a.target, a.status, a.detail_json)
          .run();
      return 0;
    });
  }
  std::vector<AuditEntry> list_audit(Id after_id, int limit) override {
    return read([=](Db& db) {
      std::vector<AuditEntry> out;
      Statement& s = db.prepare(
          "SELECT id, at, token_id, role, action, target, status, detail_json FROM audit_log WHERE id > ? ORDER BY id "
          "LIMIT ?");
      s.bind(after_id, limit);
      while (s.step())
        out.push_back({s.integer(0), s.text(1), s.optional_integer(2), s.text(3), s.text(4), s.text(5),
                       static_cast<int>(s.integer(6)), s.text(7)});
      return out;
    });
  }

  Id create_job(const Job& j) override {
    return write("job", [=](Db& db) {
      const std::string now = NowIso8601();
      db.prepare(
            "INSERT INTO job (kind, state, progress, session_id, detail_json, error, created_at, updated_at) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
          .bind(j.kind, j.state, j.progress, j.session_id, j.detail_json, j.error, now, now)
          .run();
      return db.last_insert_rowid();
    });
  }
  void update_job(Id id, const std::string& state, double progress, const std::string& error) override {
    write("job", [=](Db& db) {
      db.prepare("UPDATE job SET state = ?, progress = ?, error = ?, updated_at = ? WHERE id = ?")
          .bind(state, progress, error, NowIso8601(), id)
          .run();
      return 0;
    });
  }
  std::optional<Job> get_job(Id id) override {
    return read([=](Db& db) -> std::optional<Job> {
      Statement& s = db.prepare(
          "SELECT id, kind, state, progress, session_id, detail_json, error, created_at, updated_at FROM job WHERE id = ?");
      s.bind(id);
      std::optional<Job> out;
      if (s.step()) out = ReadJob(s);
      s.run();
      return out;
    });
  }
  std::vector<Job> list_jobs() override {
    return read([](Db& db) {
      std::vector<Job> out;
      Statement& s = db.prepare(
          "SELECT id, kind, state, progress, session_id, detail_json, error, created_at, updated_at FROM job ORDER BY id");
      s.bind();
      while (s.step()) out.push_back(ReadJob(s));
      return out;
    });
  }

  std::map<std::string, std::int64_t> table_counts() override {
    return read([](Db& db) {
      std::map<std::string, std::int64_t> out;
      for (const char* table : kTables) {
        // Table names come from the fixed list above, never from input.
        Statement& s = db.prepare(std::string("SELECT COUNT(*) FROM ") + table);
        s.bind();
        s.step();
        out[table] = s.integer(0);
        s.run();
      }
      return out;
    });
  }

 private:
  std::string path_;
  bool memory_;
  std::unique_ptr<Writer> writer_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Db>> pool_;
};

}  // namespace

std::string NowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

std::unique_ptr<Store> OpenSqliteStore(const std::string& path) { return std::make_unique<SqliteStore>(path); }

}  // namespace st::server::store
