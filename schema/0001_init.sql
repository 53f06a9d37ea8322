-- schema/0001_init.sql: the first schema of the service store (DESIGN.md, "Storage").
-- Applied in one transaction together with PRAGMA user_version = 1. Times: *_us are microseconds since
-- the session start, *_at are ISO-8601 UTC wall-clock strings.

CREATE TABLE room (
  id          INTEGER PRIMARY KEY,
  name        TEXT    NOT NULL UNIQUE,
  created_at  TEXT    NOT NULL
);

-- A trocar port of a room with its rig (rig.json of DESIGN.md, kept as given).
CREATE TABLE port (
  id          INTEGER PRIMARY KEY,
  room_id     INTEGER NOT NULL REFERENCES room(id) ON DELETE CASCADE,
  name        TEXT    NOT NULL,            -- 'P1', 'P2', ...
  rig_json    TEXT    NOT NULL DEFAULT '{}',
  UNIQUE (room_id, name)
);

-- The instrument catalog (instruments.json of DESIGN.md).
CREATE TABLE instrument (
  id                 INTEGER PRIMARY KEY,
  code               TEXT    NOT NULL UNIQUE,  -- 'red+blue', half 0 first
  name               TEXT    NOT NULL,
  type               TEXT    NOT NULL,
  marker_radius_mm   REAL    NOT NULL,
  marker_to_tip_mm   REAL    NOT NULL,
  shaft_diameter_mm  REAL    NOT NULL
);

-- People who use the service; a person may be a trainee.
CREATE TABLE person (
  id          INTEGER PRIMARY KEY,
  name        TEXT    NOT NULL,
  role        TEXT    NOT NULL CHECK (role IN ('admin', 'coordinator', 'instructor', 'trainee')),
  created_at  TEXT    NOT NULL
);

CREATE TABLE trainee (
  id          INTEGER PRIMARY KEY,
  person_id   INTEGER NOT NULL UNIQUE REFERENCES person(id) ON DELETE CASCADE,
  level       TEXT    NOT NULL DEFAULT 'novice'   -- 'novice', 'intermediate', 'expert'
);

CREATE TABLE procedure_type (
  id                   INTEGER PRIMARY KEY,
  name                 TEXT    NOT NULL UNIQUE,
  expected_duration_s  REAL    NOT NULL CHECK (expected_duration_s > 0)
);

-- A procedure in a room or a training task of a trainee.
CREATE TABLE session (
  id                 INTEGER PRIMARY KEY,
  kind               TEXT    NOT NULL CHECK (kind IN ('procedure', 'training')),
  room_id            INTEGER NOT NULL REFERENCES room(id),
  procedure_type_id  INTEGER REFERENCES procedure_type(id),
  task               TEXT,
  trainee_id         INTEGER REFERENCES trainee(id),
  state              TEXT    NOT NULL DEFAULT 'created' CHECK (state IN ('created', 'running', 'stopped')),
  created_at         TEXT    NOT NULL,
  started_at         TEXT,
  stopped_at         TEXT,
  CHECK ((kind = 'procedure' AND procedure_type_id IS NOT NULL) OR (kind = 'training' AND task IS NOT NULL))
);
CREATE INDEX session_by_room ON session(room_id, id);
CREATE INDEX session_by_trainee ON session(trainee_id, id);

-- One committed ingest batch: the idempotency key of DESIGN.md's batch (session, port, seq).
CREATE TABLE ingest_batch (
  session_id   INTEGER NOT NULL REFERENCES session(id) ON DELETE CASCADE,
  port         TEXT    NOT NULL,
  seq          INTEGER NOT NULL,
  body_sha256  TEXT    NOT NULL,
  poses        INTEGER NOT NULL,
  samples      INTEGER NOT NULL,
  committed_at TEXT    NOT NULL,
  PRIMARY KEY (session_id, port, seq)
) WITHOUT ROWID;

-- room_from_camera of a port's trocar camera.
CREATE TABLE trocar_pose (
  session_id  INTEGER NOT NULL REFERENCES session(id) ON DELETE CASCADE,
  port        TEXT    NOT NULL,
  t_us        INTEGER NOT NULL,
  x_mm REAL NOT NULL, y_mm REAL NOT NULL, z_mm REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  rms_px      REAL
);
CREATE INDEX trocar_pose_by_session ON trocar_pose(session_id, t_us);

-- One instrument observation of one port (analytics/samples/instrument_sample.h). NULL = unknown.
CREATE TABLE instrument_sample (
  session_id    INTEGER NOT NULL REFERENCES session(id) ON DELETE CASCADE,
  port          TEXT    NOT NULL,
  t_us          INTEGER NOT NULL,
  code          TEXT    NOT NULL,  -- '' when the port is empty
  insertion_mm  REAL,
  tilt_deg      REAL,
  roll_deg      REAL,
  tip_x_mm REAL, tip_y_mm REAL, tip_z_mm REAL,
  confidence    REAL    NOT NULL
);
CREATE INDEX instrument_sample_by_session ON instrument_sample(session_id, t_us);

-- Timeline events: instrument insertions and removals, phase changes, gaps.
CREATE TABLE event (
  id          INTEGER PRIMARY KEY,
  session_id  INTEGER NOT NULL REFERENCES session(id) ON DELETE CASCADE,
  t_us        INTEGER NOT NULL,
  port        TEXT    NOT NULL DEFAULT '',
  kind        TEXT    NOT NULL,     -- 'insert', 'remove', 'phase', 'gap', ...
  code        TEXT    NOT NULL DEFAULT '',
  detail_json TEXT    NOT NULL DEFAULT '{}'
);
CREATE INDEX event_by_session_time ON event(session_id, t_us);

-- Safety and anomaly alerts raised during a session.
CREATE TABLE alert (
  id          INTEGER PRIMARY KEY,
  session_id  INTEGER NOT NULL REFERENCES session(id) ON DELETE CASCADE,
  t_us        INTEGER NOT NULL,
  port        TEXT    NOT NULL DEFAULT '',
  rule        TEXT    NOT NULL,
  value       REAL,
  detail_json TEXT    NOT NULL DEFAULT '{}'
);
CREATE INDEX alert_by_session_time ON alert(session_id, t_us);

-- Final analysis of a stopped session, as the analyzer returned it.
CREATE TABLE session_metrics (
  session_id   INTEGER PRIMARY KEY REFERENCES session(id) ON DELETE CASCADE,
  metrics_json TEXT NOT NULL,
  computed_at  TEXT NOT NULL
);
CREATE TABLE session_score (
  session_id   INTEGER PRIMARY KEY REFERENCES session(id) ON DELETE CASCADE,
  score        REAL,
  score_json   TEXT NOT NULL,
  computed_at  TEXT NOT NULL
);
CREATE TABLE session_timeline (
  session_id    INTEGER PRIMARY KEY REFERENCES session(id) ON DELETE CASCADE,
  timeline_json TEXT NOT NULL,
  computed_at   TEXT NOT NULL
);

-- Bearer tokens, stored as SHA-256 of the secret; the secret itself is never stored.
CREATE TABLE api_token (
  id          INTEGER PRIMARY KEY,
  sha256      TEXT    NOT NULL UNIQUE,
  role        TEXT    NOT NULL CHECK (role IN ('admin', 'coordinator', 'instructor', 'trainee', 'device')),
  trainee_id  INTEGER REFERENCES trainee(id),
  label       TEXT    NOT NULL DEFAULT '',
  created_at  TEXT    NOT NULL,
  revoked_at  TEXT,
  CHECK (role <> 'trainee' OR trainee_id IS NOT NULL)
);

-- Every accepted write: who, what, when.
CREATE TABLE audit_log (
  id          INTEGER PRIMARY KEY,
  at          TEXT    NOT NULL,
  token_id    INTEGER,
  role        TEXT    NOT NULL,
  action      TEXT    NOT NULL,    -- 'POST /api/v1/sessions'
  target      TEXT    NOT NULL DEFAULT '',
  status      INTEGER NOT NULL,
  detail_json TEXT    NOT NULL DEFAULT '{}'
);

-- Background work (recorded-video uploads) with progress.
CREATE TABLE job (
  id          INTEGER PRIMARY KEY,
  kind        TEXT    NOT NULL,
  state       TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'done', 'failed')),
  progress    REAL    NOT NULL DEFAULT 0 CHECK (progress BETWEEN 0 AND 1),
  session_id  INTEGER REFERENCES session(id),
  detail_json TEXT    NOT NULL DEFAULT '{}',
  error       TEXT    NOT NULL DEFAULT '',
  created_at  TEXT    NOT NULL,
  updated_at  TEXT    NOT NULL
);
