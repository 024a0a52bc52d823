-- Packings that contradict their history's bracket: a jammed probe below an unjammed one
-- (bisections.anomalies) and an unjammed packing above phi_c (event history.contradiction,
-- left out of the fit). v_table counts both per history.
DROP VIEW v_table;

-- One row per history, like the paper's Table I. phi_c is the bisection's; Z_c, alpha and
-- beta come from the fit with phi_c free (the *_fixed columns: phi_c fixed from bisection).
CREATE VIEW v_table AS
SELECT p.study, p.version, p.stage, p.history_id, p.label,
       CASE WHEN p.force_law LIKE 'emulsion%' THEN 'Emulsion' ELSE 'Granular' END
         || ', mu=' || COALESCE(p.friction, 0) AS system,
       p.rate, p.rate_unit, p.n, p.seed, p.phi_c, p.hi - p.lo AS phi_c_width,
       f.phi_c AS phi_c_fit, f.phi_c_se AS phi_c_fit_se,
       f.z_c AS z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se, f.n_points,
       x.z_c AS z_c_fixed, x.alpha AS alpha_fixed, x.beta AS beta_fixed,
       p.anomalies + (SELECT COUNT(*) FROM events e WHERE e.kind = 'history.contradiction'
                      AND json_extract(e.detail, '$.history') = p.history_id) AS contradictions
FROM v_phi_c p
LEFT JOIN fits f ON f.history_id = p.history_id AND f.mode = 'free' AND f.status = 'ok'
LEFT JOIN fits x ON x.history_id = p.history_id AND x.mode = 'fixed' AND x.status = 'ok';
