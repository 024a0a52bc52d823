-- protocol.rate_unit (m/s, 1/s or dimensionless; docs/rate-unit.md) beside every rate column.
-- Jobs written before the unit existed have none and mean m/s.
DROP VIEW v_table;
DROP VIEW v_phi_c;
DROP VIEW v_results;
DROP VIEW v_jobs;

CREATE VIEW v_jobs AS
SELECT j.id AS job_id, j.hash, j.state, j.attempts, j.failure_reason,
       json_extract(j.spec, '$.scene.material')   AS material,
       json_extract(j.spec, '$.scene.force_law')  AS force_law,
       json_extract(j.spec, '$.scene.friction')   AS friction,
       json_extract(j.spec, '$.scene.n')          AS n,
       json_extract(j.spec, '$.scene.seed')       AS seed,
       json_extract(j.spec, '$.protocol.rate')    AS rate,
       COALESCE(json_extract(j.spec, '$.protocol.rate_unit'), 'm/s') AS rate_unit,
       json_extract(j.spec, '$.protocol.phi')     AS phi_target,
       j.spec
FROM jobs j;

CREATE VIEW v_results AS
SELECT v.job_id, v.hash, v.material, v.force_law, v.friction, v.n, v.seed, v.rate, v.rate_unit,
       json_extract(r.raw, '$.rate_dimensionless') AS rate_dimensionless,
       v.phi_target, r.status, r.classification, r.phi, r.pressure, r.z, r.floater_fraction,
       r.contacts, r.kinetic_energy, r.max_overlap_ratio, r.steps, r.wall_time, r.message
FROM v_jobs v JOIN results r ON r.job_id = v.job_id;

CREATE VIEW v_phi_c AS
SELECT s.name AS study, s.version, st.name AS stage, h.id AS history_id, h.label,
       json_extract(h.spec, '$.scene.material')  AS material,
       json_extract(h.spec, '$.scene.force_law') AS force_law,
       json_extract(h.spec, '$.scene.friction')  AS friction,
       json_extract(h.spec, '$.protocol.rate')   AS rate,
       COALESCE(json_extract(h.spec, '$.protocol.rate_unit'), 'm/s') AS rate_unit,
       json_extract(h.spec, '$.scene.n')         AS n,
       b.status, b.lo, b.hi, b.hi - b.lo AS width, b.phi_c, b.probes, b.max_probes,
       b.anomalies, b.message
FROM bisections b
JOIN histories h ON h.id = b.history_id
JOIN stages st ON st.id = h.stage_id
JOIN studies s ON s.id = st.study_id;

-- One row per history, like the paper's Table I. phi_c is the bisection's; Z_c, alpha and
-- beta come from the fit with phi_c free (the *_fixed columns: phi_c fixed from bisection).
CREATE VIEW v_table AS
SELECT p.study, p.version, p.history_id, p.label,
       CASE WHEN p.force_law LIKE 'emulsion%' THEN 'Emulsion' ELSE 'Granular' END
         || ', mu=' || COALESCE(p.friction, 0) AS system,
       p.rate, p.rate_unit, p.phi_c, p.hi - p.lo AS phi_c_width,
       f.phi_c AS phi_c_fit, f.phi_c_se AS phi_c_fit_se,
       f.z_c AS z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se, f.n_points,
       x.z_c AS z_c_fixed, x.alpha AS alpha_fixed, x.beta AS beta_fixed
FROM v_phi_c p
LEFT JOIN fits f ON f.history_id = p.history_id AND f.mode = 'free' AND f.status = 'ok'
LEFT JOIN fits x ON x.history_id = p.history_id AND x.mode = 'fixed' AND x.status = 'ok';
