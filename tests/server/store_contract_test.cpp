// The storage contract (server/store/store.h) on in-memory SQLite: every backend must pass these.
// Each test names the promise it checks.
#include <catch2/catch.hpp>

#include <functional>
#include <thread>

#include "server/store/sqlite_db.h"
#include "server/store/store.h"

namespace store = st::server::store;

namespace {

std::unique_ptr<store::Store> NewStore() { return store::OpenSqliteStore(":memory:"); }

store::IngestBatch Batch(store::Id session, const std::string& port, std::int64_t seq, int samples) {
  store::IngestBatch b;
  b.session_id = session;
  b.port = port;
  b.seq = seq;
  b.body_sha256 = "hash-" + port + std::to_string(seq) + "-" + std::to_string(samples);
  for (int i = 0; i < samples; ++i) {
    st::analytics::InstrumentSample s;
    s.port = port;
    s.t_us = seq * 1000000 + i * 33333;
    s.code = "red+blue";
    s.insertion_mm = 100 + i;
    s.tip_in_room_mm = {1.0 * i, 2.0, 3.0};
    s.confidence = 0.9;
    b.samples.push_back(s);
  }
  store::TrocarPose p;
  p.t_us = seq * 1000000;
  b.poses.push_back(p);
  return b;
}

store::Id RunningSession(store::Store& s) {
  const auto room = s.create_room("OR " + std::to_string(s.list_rooms().size() + 1));
  store::Session x;
  x.kind = "training";
  x.room_id = room;
  x.task = "peg_transfer";
  const auto id = s.create_session(x);
  REQUIRE(s.transition_session(id, store::SessionState::kCreated, store::SessionState::kRunning));
  return id;
}

}  // namespace

TEST_CASE("store: migrations bring a new database to the latest version in one step each", "[server][store]") {
  store::Db db(":memory:");
  CHECK(store::ApplyMigrations(db) == store::LatestSchemaVersion());
  CHECK(store::LatestSchemaVersion() >= 1);
  // Applying again is a no-op, not a re-run (CREATE TABLE would fail).
  CHECK(store::ApplyMigrations(db) == store::LatestSchemaVersion());
  auto& fk = db.prepare("PRAGMA foreign_keys");
  fk.bind();
  REQUIRE(fk.step());
  CHECK(fk.integer(0) == 1);
  fk.run();
}

TEST_CASE("store: a batch is committed once, a replay is a duplicate, other content a conflict", "[server][store]") {
  auto s = NewStore();
  const auto session = RunningSession(*s);
  CHECK(s->commit_batch(Batch(session, "P1", 1, 10)) == store::BatchOutcome::kCommitted);
  CHECK(s->commit_batch(Batch(session, "P1", 1, 10)) == store::BatchOutcome::kDuplicate);
  CHECK(s->commit_batch(Batch(session, "P1", 1, 11)) == store::BatchOutcome::kConflict);
  CHECK(s->commit_batch(Batch(session, "P2", 1, 10)) == store::BatchOutcome::kCommitted);  // other port, same seq
  CHECK(s->count_samples(session) == 20);
  const auto samples = s->read_samples(session);
  REQUIRE(samples.size() == 20);
  CHECK(samples[6].port == "P1");  // ordered by time, then port
  CHECK(samples[6].insertion_mm == 103);
  CHECK(std::isnan(samples[0].tilt_deg));  // unknown stays unknown (NULL), not 0
  CHECK(s->read_poses(session, "P1").size() == 1);
}

TEST_CASE("store: batches go only into running sessions, and a group commits each batch or none of it",
          "[server][store]") {
  auto s = NewStore();
  const auto session = RunningSession(*s);
  const auto room = s->list_rooms().front().id;
  store::Session created;
  created.kind = "training";
  created.room_id = room;
  created.task = "t";
  const auto idle = s->create_session(created);
  CHECK(s->commit_batch(Batch(idle, "P1", 1, 5)) == store::BatchOutcome::kNotRunning);
  CHECK(s->commit_batch(Batch(4242, "P1", 1, 5)) == store::BatchOutcome::kNotRunning);
  const auto outcomes = s->commit_batches({Batch(session, "P1", 1, 5), Batch(session, "P1", 1, 5), Batch(idle, "P1", 2, 5)});
  CHECK(outcomes == std::vector<store::BatchOutcome>{store::BatchOutcome::kCommitted, store::BatchOutcome::kDuplicate,
                                                     store::BatchOutcome::kNotRunning});
  CHECK(s->count_samples(session) == 5);
  CHECK(s->table_counts().at("instrument_sample") == 5);
}

TEST_CASE("store: concurrent writers all commit, each exactly once", "[server][store]") {
  auto s = NewStore();
  const auto session = RunningSession(*s);
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&, k] {
      for (int seq = 0; seq < 25; ++seq) s->commit_batch(Batch(session, "P" + std::to_string(k), seq, 4));
    });
  for (auto& t : threads) t.join();
  CHECK(s->count_samples(session) == 8 * 25 * 4);
  CHECK(s->table_counts().at("ingest_batch") == 8 * 25);
}

TEST_CASE("store: session state moves only forward, with filters and keyset paging", "[server][store]") {
  auto s = NewStore();
  const auto a = RunningSession(*s);
  CHECK_FALSE(s->transition_session(a, store::SessionState::kCreated, store::SessionState::kRunning));
  CHECK(s->transition_session(a, store::SessionState::kRunning, store::SessionState::kStopped));
  CHECK_FALSE(s->transition_session(a, store::SessionState::kRunning, store::SessionState::kStopped));
  const auto stopped = *s->get_session(a);
  CHECK(stopped.state == store::SessionState::kStopped);
  CHECK(stopped.started_at.has_value());
  CHECK(stopped.stopped_at.has_value());
  for (int i = 0; i < 6; ++i) RunningSession(*s);
  store::SessionFilter f;
  f.state = store::SessionState::kRunning;
  f.limit = 4;
  const auto first = s->list_sessions(f);
  REQUIRE(first.size() == 4);
  f.after_id = first.back().id;
  const auto second = s->list_sessions(f);
  CHECK(second.size() == 2);
  CHECK(second.front().id > first.back().id);
  f.limit = 0;
  CHECK_THROWS_AS(s->list_sessions(f), std::invalid_argument);
}

TEST_CASE("store: rules of the data are std::invalid_argument and write nothing", "[server][store]") {
  auto s = NewStore();
  s->create_room("OR 1");
  const auto before = s->table_counts();
  CHECK_THROWS_AS(s->create_room("OR 1"), std::invalid_argument);  // unique name
  store::Session bad;
  bad.kind = "procedure";
  bad.room_id = 999;  // no such room
  bad.procedure_type_id = 1;
  CHECK_THROWS_AS(s->create_session(bad), std::invalid_argument);
  CHECK(s->table_counts() == before);
}

TEST_CASE("store: tokens are found by hash and revoked once, audit and jobs keep what was written", "[server][store]") {
  auto s = NewStore();
  store::TokenRecord t;
  t.sha256_hex = std::string(64, 'a');
  t.role = "device";
  const auto id = s->create_token(t);
  REQUIRE(s->find_token(t.sha256_hex));
  CHECK_FALSE(s->find_token(std::string(64, 'b')));
  CHECK(s->revoke_token(id));
  CHECK_FALSE(s->revoke_token(id));
  CHECK(s->find_token(t.sha256_hex)->revoked_at.has_value());
  t.role = "trainee";  // a trainee token must name its trainee
  t.sha256_hex = std::string(64, 'c');
  CHECK_THROWS_AS(s->create_token(t), std::invalid_argument);

  store::AuditEntry a;
  a.role = "admin";
  a.action = "POST /api/v1/rooms";
  a.status = 201;
  s->append_audit(a);
  s->append_audit(a);
  const auto log = s->list_audit(0, 10);
  REQUIRE(log.size() == 2);
  CHECK(s->list_audit(log[0].id, 10).size() == 1);

  store::Job j;
  j.kind = "video_upload";
  const auto job = s->create_job(j);
  s->update_job(job, "running", 0.5, "");
  CHECK(s->get_job(job)->progress == 0.5);
  CHECK_THROWS_AS(s->update_job(job, "running", 1.5, ""), std::invalid_argument);  // progress is 0..1
}

TEST_CASE("store: results, events and alerts of a session round-trip", "[server][store]") {
  auto s = NewStore();
  const auto session = RunningSession(*s);
  s->add_events({{0, session, 1000, "P1", "insert", "red+blue", "{}"}, {0, session, 500, "P1", "phase", "", "{\"a\":1}"}});
  const auto events = s->list_events(session);
  REQUIRE(events.size() == 2);
  CHECK(events[0].t_us == 500);  // time order
  s->add_alerts({{0, session, 10, "P2", "tip_speed", 2000.0, "{}"}});
  CHECK(s->list_alerts(session).at(0).value == 2000.0);
  CHECK_FALSE(s->get_result(session));
  store::SessionResult r;
  r.metrics_json = "{\"m\":1}";
  r.score_json = "{\"score\":50}";
  r.timeline_json = "{}";
  r.score = 50;
  s->put_result(session, r);
  const auto back = s->get_result(session);
  REQUIRE(back);
  CHECK(back->metrics_json == r.metrics_json);
  CHECK(back->score == 50);
}
