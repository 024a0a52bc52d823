-- jamlab study database, version 1.
-- Every state change of a job, attempt or bisection is written together with a row in events,
-- in one transaction, so the log and the state can never disagree after a crash.

CREATE TABLE builds (
  id          INTEGER PRIMARY KEY,
  component   TEXT NOT NULL CHECK (component IN ('orchestrator', 'worker')),
  version     TEXT NOT NULL,
  git_commit  TEXT NOT NULL,
  compiler    TEXT NOT NULL DEFAULT '',
  build_type  TEXT NOT NULL DEFAULT '',
  flags       TEXT NOT NULL DEFAULT '',
  first_seen  TEXT NOT NULL,
  UNIQUE (component, version, git_commit, compiler, build_type, flags)
);

-- One row per orchestrator process; the heartbeat tells a later process whether this one is
-- still alive (same host: its pid; another host: the heartbeat's age).
CREATE TABLE sessions (
  id            INTEGER PRIMARY KEY,
  build_id      INTEGER REFERENCES builds(id),
  host          TEXT NOT NULL,
  pid           INTEGER NOT NULL,
  command       TEXT NOT NULL,
  executor      TEXT NOT NULL,
  slots         INTEGER NOT NULL,   -- workers it runs at once (--jobs)
  started_at    TEXT NOT NULL,
  heartbeat_at  TEXT NOT NULL,
  ended_at      TEXT,
  end_reason    TEXT
);

-- A study name can have several versions; each version is one exact content (content_hash).
CREATE TABLE studies (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL,
  version       INTEGER NOT NULL,
  content_hash  TEXT NOT NULL,
  spec          TEXT NOT NULL,
  seed          INTEGER NOT NULL,
  created_at    TEXT NOT NULL,
  UNIQUE (name, version),
  UNIQUE (name, content_hash)
);

CREATE TABLE stages (
  id        INTEGER PRIMARY KEY,
  study_id  INTEGER NOT NULL REFERENCES studies(id),
  idx       INTEGER NOT NULL,
  name      TEXT NOT NULL,
  kind      TEXT NOT NULL CHECK (kind IN ('grid', 'bisection', 'scaling')),
  spec      TEXT NOT NULL,
  status    TEXT NOT NULL DEFAULT 'pending' CHECK (status IN ('pending', 'active', 'done')),
  UNIQUE (study_id, name)
);

-- A history is one combination of the non-phi job fields: the same initial configuration
-- compressed to different target volume fractions.
CREATE TABLE histories (
  id        INTEGER PRIMARY KEY,
  stage_id  INTEGER NOT NULL REFERENCES stages(id),
  hash      TEXT NOT NULL,
  params    TEXT NOT NULL,   -- the overrides that define it, {"scene.friction": 0.3, ...}
  spec      TEXT NOT NULL,   -- the full job without protocol.phi, seed filled in
  label     TEXT NOT NULL,
  UNIQUE (stage_id, hash)
);

-- A job is identified by the hash of its canonical spec; the same job requested by two stages
-- or two study versions runs once.
CREATE TABLE jobs (
  id              INTEGER PRIMARY KEY,
  hash            TEXT NOT NULL UNIQUE,
  spec            TEXT NOT NULL,
  state           TEXT NOT NULL DEFAULT 'pending'
                    CHECK (state IN ('pending', 'running', 'done', 'failed')),
  priority        INTEGER NOT NULL DEFAULT 0,
  attempts        INTEGER NOT NULL DEFAULT 0,   -- attempts started so far
  failures        INTEGER NOT NULL DEFAULT 0,   -- attempts that count against the retry limit
  failure_reason  TEXT,                         -- set when state = 'failed'
  created_at      TEXT NOT NULL,
  updated_at      TEXT NOT NULL
);
CREATE INDEX jobs_by_state ON jobs(state, priority DESC, id);

-- Which stage (and history) asked for a job, and why.
CREATE TABLE job_uses (
  job_id      INTEGER NOT NULL REFERENCES jobs(id),
  stage_id    INTEGER NOT NULL REFERENCES stages(id),
  history_id  INTEGER REFERENCES histories(id),
  role        TEXT NOT NULL CHECK (role IN ('grid', 'probe', 'scaling')),
  PRIMARY KEY (job_id, stage_id)
);
CREATE INDEX job_uses_by_stage ON job_uses(stage_id, history_id);

-- One row per try of a job. state 'yielded' (the worker checkpointed on request and can
-- continue from resume_from) and external_id (a Slurm job id) are there for batch executors.
CREATE TABLE attempts (
  id            INTEGER PRIMARY KEY,
  job_id        INTEGER NOT NULL REFERENCES jobs(id),
  number        INTEGER NOT NULL,
  session_id    INTEGER REFERENCES sessions(id),
  executor      TEXT NOT NULL,
  host          TEXT NOT NULL DEFAULT '',
  pid           INTEGER,
  external_id   TEXT,
  work_dir      TEXT NOT NULL,
  resume_from   TEXT,
  state         TEXT NOT NULL DEFAULT 'running'
                  CHECK (state IN ('running', 'succeeded', 'failed', 'lost', 'yielded',
                                   'cancelled')),
  started_at    TEXT NOT NULL,
  heartbeat_at  TEXT NOT NULL,
  ended_at      TEXT,
  exit_code     INTEGER,
  term_signal   INTEGER,
  reason        TEXT,    -- ok, bad_input, unstable, internal_error, crashed, timed_out,
                         -- corrupt_result, orchestrator_died, yielded, cancelled
  message       TEXT,
  UNIQUE (job_id, number)
);
CREATE INDEX attempts_by_state ON attempts(state);

CREATE TABLE events (
  id          INTEGER PRIMARY KEY,
  at          TEXT NOT NULL,
  session_id  INTEGER REFERENCES sessions(id),
  kind        TEXT NOT NULL,
  study_id    INTEGER REFERENCES studies(id),
  job_id      INTEGER REFERENCES jobs(id),
  attempt_id  INTEGER REFERENCES attempts(id),
  bisection_id INTEGER REFERENCES bisections(id),
  detail      TEXT NOT NULL DEFAULT '{}'
);
CREATE INDEX events_by_job ON events(job_id);
CREATE TRIGGER events_append_only_update BEFORE UPDATE ON events
  BEGIN SELECT RAISE(ABORT, 'events is append-only'); END;
CREATE TRIGGER events_append_only_delete BEFORE DELETE ON events
  BEGIN SELECT RAISE(ABORT, 'events is append-only'); END;

CREATE TABLE results (
  job_id              INTEGER PRIMARY KEY REFERENCES jobs(id),
  attempt_id          INTEGER NOT NULL REFERENCES attempts(id),
  worker_build_id     INTEGER REFERENCES builds(id),
  status              TEXT NOT NULL,
  message             TEXT,
  classification      TEXT,
  phi                 REAL,
  box                 REAL,
  pressure            REAL,
  kinetic_pressure    REAL,
  z                   REAL,
  floater_fraction    REAL,
  contacts            INTEGER,
  kinetic_energy      REAL,
  rotational_kinetic_energy REAL,
  max_overlap         REAL,
  max_overlap_ratio   REAL,
  steps               INTEGER,
  compression_steps   INTEGER,
  relax_steps         INTEGER,
  sim_time            REAL,
  dt                  REAL,
  wall_time           REAL,
  particle_steps_per_second REAL,
  raw                 TEXT NOT NULL,   -- result.json as ingested
  ingested_at         TEXT NOT NULL
);

-- Scalar measurements (result.measurements.*), by dotted name.
CREATE TABLE measurements (
  job_id  INTEGER NOT NULL REFERENCES jobs(id),
  name    TEXT NOT NULL,
  value   REAL,
  PRIMARY KEY (job_id, name)
);

-- Histogram-like measurements ({edges, values, counts} objects), stored as JSON arrays.
CREATE TABLE distributions (
  job_id  INTEGER NOT NULL REFERENCES jobs(id),
  kind    TEXT NOT NULL,
  edges   TEXT NOT NULL,
  "values" TEXT NOT NULL,
  counts  TEXT,
  PRIMARY KEY (job_id, kind)
);

CREATE TABLE bisections (
  id           INTEGER PRIMARY KEY,
  history_id   INTEGER NOT NULL UNIQUE REFERENCES histories(id),
  lo           REAL NOT NULL,
  hi           REAL NOT NULL,
  tolerance    REAL NOT NULL,
  max_probes   INTEGER NOT NULL,
  probes       INTEGER NOT NULL DEFAULT 0,
  round        INTEGER NOT NULL DEFAULT 0,
  status       TEXT NOT NULL DEFAULT 'running'
                 CHECK (status IN ('running', 'converged', 'exhausted', 'no_bracket', 'failed')),
  phi_c        REAL,
  anomalies    INTEGER NOT NULL DEFAULT 0,
  message      TEXT,
  updated_at   TEXT NOT NULL
);

CREATE TABLE bisection_probes (
  bisection_id  INTEGER NOT NULL REFERENCES bisections(id),
  round         INTEGER NOT NULL,
  phi           REAL NOT NULL,
  job_id        INTEGER NOT NULL REFERENCES jobs(id),
  jammed        INTEGER,          -- NULL until the job is done (or when it failed)
  anomaly       INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (bisection_id, round, phi)
);

-- One row per history and phi_c mode ('free': fitted; 'fixed': the bisection's phi_c).
-- sigma = A (phi - phi_c)^alpha and Z - Z_c = B (phi - phi_c)^beta, fitted jointly.
CREATE TABLE fits (
  id          INTEGER PRIMARY KEY,
  stage_id    INTEGER NOT NULL REFERENCES stages(id),
  history_id  INTEGER NOT NULL REFERENCES histories(id),
  mode        TEXT NOT NULL CHECK (mode IN ('free', 'fixed')),
  status      TEXT NOT NULL,   -- ok, too_few_points, failed
  message     TEXT,
  phi_c REAL, phi_c_se REAL,
  z_c   REAL, z_c_se   REAL,
  alpha REAL, alpha_se REAL,
  a     REAL, a_se     REAL,
  beta  REAL, beta_se  REAL,
  b     REAL, b_se     REAL,
  n_points    INTEGER NOT NULL,
  points      TEXT NOT NULL,   -- [[phi, pressure, z, job_id], ...]
  created_at  TEXT NOT NULL,
  UNIQUE (stage_id, history_id, mode)
);
