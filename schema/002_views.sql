-- Views for `sqlite3 X.db`; they name job parameters as columns so nobody needs json_extract.

CREATE VIEW v_jobs AS
SELECT j.id AS job_id, j.hash, j.state, j.attempts, j.failure_reason,
       json_extract(j.spec, '$.scene.material')   AS material,
       json_extract(j.spec, '$.scene.force_law')  AS force_law,
       json_extract(j.spec, '$.scene.friction')   AS friction,
       json_extract(j.spec, '$.scene.n')          AS n,
       json_extract(j.spec, '$.scene.seed')       AS seed,
       json_extract(j.spec, '$.protocol.rate')    AS rate,
       json_extract(j.spec, '$.protocol.phi')     AS phi_target,
       j.spec
FROM jobs j;

CREATE VIEW v_status AS
SELECT s.name AS study, s.version, st.name AS stage, st.kind, j.state, COUNT(*) AS jobs
FROM studies s
JOIN stages st ON st.study_id = s.id
JOIN job_uses u ON u.stage_id = st.id
JOIN jobs j ON j.id = u.job_id
GROUP BY s.id, st.id, j.state
ORDER BY s.name, s.version, st.idx, j.state;

CREATE VIEW v_results AS
SELECT v.job_id, v.hash, v.material, v.force_law, v.friction, v.n, v.seed, v.rate,
       v.phi_target, r.status, r.classification, r.phi, r.pressure, r.z, r.floater_fraction,
       r.contacts, r.kinetic_energy, r.max_overlap_ratio, r.steps, r.wall_time, r.message
FROM v_jobs v JOIN results r ON r.job_id = v.job_id;

CREATE VIEW v_phi_c AS
SELECT s.name AS study, s.version, st.name AS stage, h.id AS history_id, h.label,
       json_extract(h.spec, '$.scene.material')  AS material,
       json_extract(h.spec, '$.scene.force_law') AS force_law,
       json_extract(h.spec, '$.scene.friction')  AS friction,
       json_extract(h.spec, '$.protocol.rate')   AS rate,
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
       p.rate, p.phi_c, p.hi - p.lo AS phi_c_width,
       f.phi_c AS phi_c_fit, f.phi_c_se AS phi_c_fit_se,
       f.z_c AS z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se, f.n_points,
       x.z_c AS z_c_fixed, x.alpha AS alpha_fixed, x.beta AS beta_fixed
FROM v_phi_c p
LEFT JOIN fits f ON f.history_id = p.history_id AND f.mode = 'free' AND f.status = 'ok'
LEFT JOIN fits x ON x.history_id = p.history_id AND x.mode = 'fixed' AND x.status = 'ok';
