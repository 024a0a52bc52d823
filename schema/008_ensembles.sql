-- Error bars (docs/statistics.md): per-history fit quality and bootstrap intervals, and
-- ensembles, the histories of one bisection stage that differ only in scene.seed, with phi_c
-- over the seeds and the jamming window over all their probes. Both are derived from finished
-- work and recomputed by `jamlab run` whenever that work changes.
ALTER TABLE fits ADD COLUMN quality TEXT;          -- consistent | ill-conditioned | failed
ALTER TABLE fits ADD COLUMN quality_causes TEXT;   -- '; '-separated, NULL when consistent
ALTER TABLE fits ADD COLUMN boot_replicates INTEGER;
ALTER TABLE fits ADD COLUMN phi_c_lo REAL;         -- 68 % bootstrap intervals (free fit only)
ALTER TABLE fits ADD COLUMN phi_c_hi REAL;
ALTER TABLE fits ADD COLUMN z_c_lo REAL;
ALTER TABLE fits ADD COLUMN z_c_hi REAL;
ALTER TABLE fits ADD COLUMN alpha_lo REAL;
ALTER TABLE fits ADD COLUMN alpha_hi REAL;
ALTER TABLE fits ADD COLUMN beta_lo REAL;
ALTER TABLE fits ADD COLUMN beta_hi REAL;

CREATE TABLE ensembles (
  id                INTEGER PRIMARY KEY,
  stage_id          INTEGER NOT NULL REFERENCES stages(id),
  key               TEXT NOT NULL,   -- canonical history spec without scene.seed
  label             TEXT NOT NULL,
  fingerprint       TEXT NOT NULL,   -- the inputs the row was computed from
  n_seeds           INTEGER NOT NULL,  -- histories with a phi_c
  seeds             TEXT NOT NULL,   -- [{"seed", "history_id", "phi_c"}, ...]
  phi_c_mean        REAL, phi_c_sd REAL, phi_c_se REAL,
  phi_c_ci68        REAL,            -- half-width: Student t (n_seeds - 1 dof) times se
  phi_half          REAL,            -- where P(jammed) = 1/2, probit over all probes
  phi_half_se       REAL,            -- cluster-robust by seed
  phi_half_ci68     REAL,
  window_width      REAL,            -- phi from P = 0.16 to P = 0.84
  window_unresolved INTEGER NOT NULL DEFAULT 0,  -- no probe contradicts another: an upper bound
  window_message    TEXT,
  n_probes          INTEGER NOT NULL DEFAULT 0,
  fit_status        TEXT,            -- pooled scaling fit, each seed about its own phi_c
  fit_message       TEXT,
  z_c REAL, z_c_se REAL, alpha REAL, alpha_se REAL, beta REAL, beta_se REAL,
  n_points          INTEGER NOT NULL DEFAULT 0,
  boot_replicates   INTEGER NOT NULL DEFAULT 0,  -- resampled over seeds, then packings
  z_c_lo REAL, z_c_hi REAL, alpha_lo REAL, alpha_hi REAL, beta_lo REAL, beta_hi REAL,
  contradictions    INTEGER NOT NULL DEFAULT 0,
  updated_at        TEXT NOT NULL,
  UNIQUE (stage_id, key)
);

CREATE TABLE ensemble_members (
  ensemble_id  INTEGER NOT NULL REFERENCES ensembles(id),
  history_id   INTEGER NOT NULL REFERENCES histories(id),
  PRIMARY KEY (ensemble_id, history_id)
);

CREATE VIEW v_ensembles AS
SELECT s.name AS study, s.version, st.name AS stage, e.id AS ensemble_id, e.label,
       json_extract(e.key, '$.scene.material')  AS material,
       json_extract(e.key, '$.scene.force_law') AS force_law,
       json_extract(e.key, '$.scene.friction')  AS friction,
       json_extract(e.key, '$.protocol.rate')   AS rate,
       COALESCE(json_extract(e.key, '$.protocol.rate_unit'), 'm/s') AS rate_unit,
       json_extract(e.key, '$.scene.n')         AS n,
       e.n_seeds, e.seeds, e.phi_c_mean, e.phi_c_sd, e.phi_c_se, e.phi_c_ci68,
       e.phi_half, e.phi_half_se, e.phi_half_ci68, e.window_width, e.window_unresolved,
       e.window_message, e.n_probes, e.fit_status, e.fit_message, e.z_c, e.z_c_se,
       e.alpha, e.alpha_se, e.beta, e.beta_se, e.n_points, e.boot_replicates,
       e.z_c_lo, e.z_c_hi, e.alpha_lo, e.alpha_hi, e.beta_lo, e.beta_hi, e.contradictions
FROM ensembles e
JOIN stages st ON st.id = e.stage_id
JOIN studies s ON s.id = st.study_id;

DROP VIEW v_table;
DROP VIEW v_phi_c;

CREATE VIEW v_phi_c AS
SELECT s.name AS study, s.version, st.name AS stage, h.id AS history_id, h.label,
       json_extract(h.spec, '$.scene.material')  AS material,
       json_extract(h.spec, '$.scene.force_law') AS force_law,
       json_extract(h.spec, '$.scene.friction')  AS friction,
       json_extract(h.spec, '$.protocol.rate')   AS rate,
       COALESCE(json_extract(h.spec, '$.protocol.rate_unit'), 'm/s') AS rate_unit,
       json_extract(h.spec, '$.scene.n')         AS n,
       json_extract(h.spec, '$.scene.seed')      AS seed,
       b.status, b.lo, b.hi, b.hi - b.lo AS width, b.phi_c, b.probes, b.max_probes,
       b.anomalies, b.message,
       e.id AS ensemble_id, e.n_seeds, e.phi_c_mean, e.phi_c_se, e.phi_c_sd, e.phi_c_ci68
FROM bisections b
JOIN histories h ON h.id = b.history_id
JOIN stages st ON st.id = h.stage_id
JOIN studies s ON s.id = st.study_id
LEFT JOIN ensemble_members m ON m.history_id = h.id
LEFT JOIN ensembles e ON e.id = m.ensemble_id;

-- One row per history, like the paper's Table I. phi_c is the bisection's, with its
-- ensemble's mean over seeds beside it; Z_c, alpha and beta come from the fit with phi_c free,
-- the *_fixed columns from the fit with phi_c fixed at the bisection's; quality says whether
-- the two can be believed (fit_causes names why not).
CREATE VIEW v_table AS
SELECT p.study, p.version, p.stage, p.history_id, p.label,
       CASE WHEN p.force_law LIKE 'emulsion%' THEN 'Emulsion' ELSE 'Granular' END
         || ', mu=' || COALESCE(p.friction, 0) AS system,
       p.rate, p.rate_unit, p.n, p.seed, p.phi_c, p.hi - p.lo AS phi_c_width,
       p.ensemble_id, p.n_seeds, p.phi_c_mean, p.phi_c_se, p.phi_c_sd, p.phi_c_ci68,
       f.phi_c AS phi_c_fit, f.phi_c_se AS phi_c_fit_se,
       f.z_c AS z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se, f.n_points,
       f.z_c_lo, f.z_c_hi, f.alpha_lo, f.alpha_hi, f.beta_lo, f.beta_hi,
       x.z_c AS z_c_fixed, x.z_c_se AS z_c_fixed_se, x.alpha AS alpha_fixed,
       x.alpha_se AS alpha_fixed_se, x.beta AS beta_fixed, x.beta_se AS beta_fixed_se,
       x.z_c_lo AS z_c_fixed_lo, x.z_c_hi AS z_c_fixed_hi,
       x.alpha_lo AS alpha_fixed_lo, x.alpha_hi AS alpha_fixed_hi,
       (SELECT q.quality FROM fits q WHERE q.history_id = p.history_id
        ORDER BY q.mode LIMIT 1) AS fit_quality,
       (SELECT q.quality_causes FROM fits q WHERE q.history_id = p.history_id
        ORDER BY q.mode LIMIT 1) AS fit_causes,
       p.anomalies + (SELECT COUNT(*) FROM events e WHERE e.kind = 'history.contradiction'
                      AND json_extract(e.detail, '$.history') = p.history_id) AS contradictions
FROM v_phi_c p
LEFT JOIN fits f ON f.history_id = p.history_id AND f.mode = 'free' AND f.status = 'ok'
LEFT JOIN fits x ON x.history_id = p.history_id AND x.mode = 'fixed' AND x.status = 'ok';
