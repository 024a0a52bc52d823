#include "store/status_queries.hpp"

namespace jamlab::orch {

namespace {

// v_phi_c's bracket of each history of the study, then its cost: the sums over its stage's
// jobs on this history, the span of the attempts since this version was created, and the
// counts of branched probes, reused jobs, worker binaries and contradictions.
constexpr const char* kBisectionSql =
    "SELECT v.label, v.status, v.lo, v.hi, v.probes, v.max_probes, v.phi_c, v.anomalies,"
    " v.message,"
    " (SELECT SUM(r.steps) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
    "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id),"
    " (SELECT SUM(r.compression_steps) FROM job_uses u JOIN results r"
    "  ON r.job_id=u.job_id WHERE u.history_id=v.history_id"
    "  AND u.stage_id=hs.stage_id),"
    " (SELECT SUM(r.wall_time) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
    "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id),"
    " (SELECT (julianday(MAX(a.ended_at)) - julianday(MIN(a.started_at))) * 86400.0"
    "  FROM job_uses u JOIN attempts a ON a.job_id=u.job_id"
    "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id"
    "  AND a.started_at >= s.created_at),"
    " (SELECT COUNT(*) FROM job_uses u JOIN jobs j ON j.id=u.job_id"
    "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id"
    "  AND json_extract(j.spec, '$.protocol.start.kind')='checkpoint'),"
    " (SELECT COUNT(*) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
    "  JOIN attempts a ON a.id=r.attempt_id WHERE u.history_id=v.history_id"
    "  AND u.stage_id=hs.stage_id AND a.started_at < s.created_at),"
    " (SELECT COUNT(DISTINCT a.worker_sha) FROM job_uses u JOIN results r"
    "  ON r.job_id=u.job_id JOIN attempts a ON a.id=r.attempt_id"
    "  WHERE u.history_id=v.history_id),"
    " (SELECT COUNT(*) FROM events e WHERE e.kind='history.contradiction'"
    "  AND json_extract(e.detail, '$.history')=v.history_id)"
    " FROM v_phi_c v JOIN studies s ON s.name=v.study AND s.version=v.version"
    " JOIN histories hs ON hs.id=v.history_id"
    " WHERE s.id=? ORDER BY v.history_id";

BisectionSummary bisection_summary(const Statement& b) {
  BisectionSummary s;
  s.label = b.text(0);
  s.status = b.text(1);
  s.lo = b.real(2);
  s.hi = b.real(3);
  s.probes = b.int64(4);
  s.max_probes = b.int64(5);
  s.phi_c = b.opt_real(6);
  s.anomalies = b.int64(7);
  s.message = b.opt_text(8);
  s.steps = b.opt_int64(9).value_or(0);
  s.compression_steps = b.opt_int64(10).value_or(0);
  s.worker_wall_s = b.opt_real(11).value_or(0.0);
  s.elapsed_s = b.opt_real(12).value_or(0.0);
  s.branched_probes = b.opt_int64(13).value_or(0);
  s.reused_jobs = b.int64(14);
  s.worker_builds = b.int64(15);
  s.contradictions = b.int64(16);
  return s;
}

}  // namespace

std::vector<StudySummary> list_studies(Db& db) {
  Statement q(db, "SELECT id, name, version, created_at FROM studies ORDER BY id");
  std::vector<StudySummary> out;
  while (q.step()) out.push_back({q.int64(0), q.text(1), q.int64(2), q.text(3)});
  return out;
}

std::vector<StageJobCounts> stage_job_counts(Db& db, std::int64_t study_id) {
  Statement q(db,
              "SELECT st.name, st.kind, st.status, SUM(j.state='pending'), SUM(j.state='running'),"
              " SUM(j.state='done'), SUM(j.state='failed') FROM stages st LEFT JOIN job_uses u"
              " ON u.stage_id=st.id LEFT JOIN jobs j ON j.id=u.job_id WHERE st.study_id=?"
              " GROUP BY st.id ORDER BY st.idx");
  q.bind(1, study_id);
  std::vector<StageJobCounts> out;
  // A stage without jobs sums to NULL: none of each.
  while (q.step())
    out.push_back({q.text(0), q.text(1), q.text(2), q.opt_int64(3).value_or(0),
                   q.opt_int64(4).value_or(0), q.opt_int64(5).value_or(0),
                   q.opt_int64(6).value_or(0)});
  return out;
}

std::vector<BisectionSummary> bisection_summaries(Db& db, std::int64_t study_id) {
  Statement q(db, kBisectionSql);
  q.bind(1, study_id);
  std::vector<BisectionSummary> out;
  while (q.step()) out.push_back(bisection_summary(q));
  return out;
}

std::vector<FailureCount> failure_counts(Db& db) {
  Statement q(db, "SELECT failure_reason, COUNT(*) FROM jobs WHERE state='failed' GROUP BY 1");
  std::vector<FailureCount> out;
  while (q.step()) out.push_back({q.text(0), q.int64(1)});
  return out;
}

std::optional<OpenSession> latest_open_session(Db& db) {
  Statement q(db,
              "SELECT pid, host, heartbeat_at, slots FROM sessions WHERE ended_at IS NULL"
              " ORDER BY id DESC LIMIT 1");
  if (!q.step()) return std::nullopt;
  return OpenSession{q.int64(0), q.text(1), q.text(2), static_cast<int>(q.int64(3))};
}

QueueEstimate queue_estimate(Db& db) {
  Statement q(db,
              "SELECT AVG((julianday(ended_at)-julianday(started_at))*86400.0),"
              " (SELECT COUNT(*) FROM jobs WHERE state IN ('pending','running')) FROM attempts"
              " WHERE state='succeeded'");
  q.step();
  return {q.opt_real(0), q.int64(1)};
}

}  // namespace jamlab::orch
