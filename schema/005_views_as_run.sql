-- Views that say what each job ran with, and where it belongs (docs/orchestrator.md, Views).
-- The scene and protocol columns are the effective values: what result.json echoes as run
-- (every default filled in), else, before a result exists, what the job asked for. A job used
-- by several stages or study versions has one row per use.
DROP VIEW v_table;
DROP VIEW v_phi_c;
DROP VIEW v_results;
DROP VIEW v_jobs;

-- One row per use of a job: study, version, stage, history, role, then the job.
CREATE VIEW v_job_uses AS
SELECT u.job_id, s.name AS study, s.version, st.name AS stage, u.history_id, h.label AS history,
       u.role
FROM job_uses u
JOIN stages st ON st.id = u.stage_id
JOIN studies s ON s.id = st.study_id
LEFT JOIN histories h ON h.id = u.history_id;

CREATE VIEW v_jobs AS
SELECT j.id AS job_id, j.hash, x.study, x.version, x.stage, x.history_id, x.history, x.role,
       j.state, j.attempts, j.failure_reason,
       COALESCE(json_extract(r.raw, '$.job.scene.material'), json_extract(j.spec, '$.scene.material')) AS material,
       COALESCE(json_extract(r.raw, '$.job.scene.force_law'), json_extract(j.spec, '$.scene.force_law')) AS force_law,
       COALESCE(json_extract(r.raw, '$.job.scene.friction'), json_extract(j.spec, '$.scene.friction')) AS friction,
       COALESCE(json_extract(r.raw, '$.job.scene.n'), json_extract(j.spec, '$.scene.n')) AS n,
       COALESCE(json_extract(r.raw, '$.job.scene.radius'), json_extract(j.spec, '$.scene.radius')) AS radius,
       COALESCE(json_extract(r.raw, '$.job.scene.density'), json_extract(j.spec, '$.scene.density')) AS density,
       COALESCE(json_extract(r.raw, '$.job.scene.shear_modulus'), json_extract(j.spec, '$.scene.shear_modulus')) AS shear_modulus,
       COALESCE(json_extract(r.raw, '$.job.scene.poisson_ratio'), json_extract(j.spec, '$.scene.poisson_ratio')) AS poisson_ratio,
       COALESCE(json_extract(r.raw, '$.job.scene.surface_tension'), json_extract(j.spec, '$.scene.surface_tension')) AS surface_tension,
       COALESCE(json_extract(r.raw, '$.job.scene.damping'), json_extract(j.spec, '$.scene.damping')) AS damping,
       COALESCE(json_extract(r.raw, '$.job.scene.rotational_damping'), json_extract(j.spec, '$.scene.rotational_damping')) AS rotational_damping,
       COALESCE(json_extract(r.raw, '$.job.scene.seed'), json_extract(j.spec, '$.scene.seed')) AS seed,
       COALESCE(json_extract(r.raw, '$.job.protocol.kind'), json_extract(j.spec, '$.protocol.kind')) AS protocol_kind,
       COALESCE(json_extract(r.raw, '$.job.protocol.phi_start'), json_extract(j.spec, '$.protocol.phi_start')) AS phi_start,
       COALESCE(json_extract(r.raw, '$.job.protocol.rate'), json_extract(j.spec, '$.protocol.rate')) AS rate,
       COALESCE(json_extract(r.raw, '$.job.protocol.rate_unit'), json_extract(j.spec, '$.protocol.rate_unit'), 'm/s') AS rate_unit,
       COALESCE(json_extract(r.raw, '$.job.protocol.dt_fraction'), json_extract(j.spec, '$.protocol.dt_fraction')) AS dt_fraction,
       COALESCE(json_extract(r.raw, '$.job.protocol.dt'), json_extract(j.spec, '$.protocol.dt')) AS dt,
       COALESCE(json_extract(r.raw, '$.job.protocol.skin'), json_extract(j.spec, '$.protocol.skin')) AS skin,
       COALESCE(json_extract(r.raw, '$.job.protocol.max_overlap_ratio'), json_extract(j.spec, '$.protocol.max_overlap_ratio')) AS max_overlap_ratio,
       COALESCE(json_extract(r.raw, '$.job.protocol.start.kind'), json_extract(j.spec, '$.protocol.start.kind')) AS start_kind,
       COALESCE(json_extract(r.raw, '$.job.protocol.relax.method'), json_extract(j.spec, '$.protocol.relax.method')) AS relax_method,
       COALESCE(json_extract(r.raw, '$.job.protocol.relax.window'), json_extract(j.spec, '$.protocol.relax.window')) AS relax_window,
       COALESCE(json_extract(r.raw, '$.job.protocol.relax.tolerance'), json_extract(j.spec, '$.protocol.relax.tolerance')) AS relax_tolerance,
       COALESCE(json_extract(r.raw, '$.job.protocol.relax.max_steps'), json_extract(j.spec, '$.protocol.relax.max_steps')) AS relax_max_steps,
       COALESCE(json_extract(r.raw, '$.job.protocol.relax.stop_on_creep'), json_extract(j.spec, '$.protocol.relax.stop_on_creep')) AS relax_stop_on_creep,
       json_extract(j.spec, '$.protocol.phi') AS phi_target,
       j.spec
FROM jobs j
LEFT JOIN v_job_uses x ON x.job_id = j.id
LEFT JOIN results r ON r.job_id = j.id;

CREATE VIEW v_results AS
SELECT v.*, json_extract(r.raw, '$.rate_dimensionless') AS rate_dimensionless,
       r.status, r.classification, r.phi, r.pressure, r.z, r.floater_fraction, r.contacts,
       r.kinetic_energy, r.max_overlap_ratio AS overlap_ratio, r.steps, r.compression_steps,
       r.relax_steps, r.wall_time, r.message
FROM v_jobs v JOIN results r ON r.job_id = v.job_id;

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
       b.anomalies, b.message
FROM bisections b
JOIN histories h ON h.id = b.history_id
JOIN stages st ON st.id = h.stage_id
JOIN studies s ON s.id = st.study_id;

-- One row per history, like the paper's Table I. phi_c is the bisection's; Z_c, alpha and
-- beta come from the fit with phi_c free (the *_fixed columns: phi_c fixed from bisection).
CREATE VIEW v_table AS
SELECT p.study, p.version, p.stage, p.history_id, p.label,
       CASE WHEN p.force_law LIKE 'emulsion%' THEN 'Emulsion' ELSE 'Granular' END
         || ', mu=' || COALESCE(p.friction, 0) AS system,
       p.rate, p.rate_unit, p.n, p.seed, p.phi_c, p.hi - p.lo AS phi_c_width,
       f.phi_c AS phi_c_fit, f.phi_c_se AS phi_c_fit_se,
       f.z_c AS z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se, f.n_points,
       x.z_c AS z_c_fixed, x.alpha AS alpha_fixed, x.beta AS beta_fixed
FROM v_phi_c p
LEFT JOIN fits f ON f.history_id = p.history_id AND f.mode = 'free' AND f.status = 'ok'
LEFT JOIN fits x ON x.history_id = p.history_id AND x.mode = 'fixed' AND x.status = 'ok';
