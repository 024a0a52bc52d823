#include "store/job_queries.hpp"

namespace jamlab::orch {

namespace {

JobListRow job_list_row(const Statement& q) {
  JobListRow r;
  r.id = q.int64(0);
  r.hash_prefix = q.text(1);
  r.state = q.text(2);
  r.attempts = q.int64(3);
  r.history = q.opt_int64(4);
  r.role = q.opt_text(5);
  r.phi_target = q.opt_real(6);
  r.result_status = q.opt_text(7);
  r.classification = q.opt_text(8);
  r.pressure = q.opt_real(9);
  r.z = q.opt_real(10);
  r.failure_reason = q.opt_text(11);
  return r;
}

}  // namespace

std::vector<JobListRow> list_jobs(Db& db, const std::optional<std::string>& state,
                                  const std::optional<std::int64_t>& history) {
  Statement q(db,
              "SELECT j.id, substr(j.hash, 1, 12), j.state, j.attempts, u.history_id, u.role,"
              " json_extract(j.spec, '$.protocol.phi'), r.status, r.classification, r.pressure,"
              " r.z, j.failure_reason FROM jobs j"
              " LEFT JOIN (SELECT job_id, MIN(history_id) AS history_id, MIN(role) AS role"
              "  FROM job_uses GROUP BY job_id) u ON u.job_id = j.id"
              " LEFT JOIN results r ON r.job_id = j.id"
              " WHERE (?1 IS NULL OR j.state = ?1) AND (?2 IS NULL OR j.id IN"
              "  (SELECT job_id FROM job_uses WHERE history_id = ?2))"
              " ORDER BY j.id");
  if (state) q.bind(1, *state);
  if (history) q.bind(2, *history);
  std::vector<JobListRow> out;
  while (q.step()) out.push_back(job_list_row(q));
  return out;
}

bool job_exists(Db& db, std::int64_t id) {
  Statement q(db, "SELECT id FROM jobs WHERE id = ?");
  q.bind(1, id);
  return q.step();
}

std::vector<JobHashMatch> jobs_by_hash_prefix(Db& db, const std::string& prefix, int limit) {
  Statement q(db, "SELECT id, hash FROM jobs WHERE hash LIKE ? || '%' ORDER BY id LIMIT ?");
  q.bind(1, prefix).bind(2, limit);
  std::vector<JobHashMatch> out;
  while (q.step()) out.push_back({q.int64(0), q.text(1)});
  return out;
}

JobDetail job_detail(Db& db, std::int64_t id) {
  Statement q(db,
              "SELECT hash, state, attempts, failures, failure_reason, spec FROM jobs"
              " WHERE id = ?");
  q.bind(1, id);
  q.step();
  return {q.text(0),  q.text(1),     q.int64(2),
          q.int64(3), q.opt_text(4), nlohmann::json::parse(q.text(5))};
}

std::vector<JobUse> job_uses(Db& db, std::int64_t id) {
  Statement q(db,
              "SELECT s.name, s.version, st.name, u.role, h.id, h.label FROM job_uses u"
              " JOIN stages st ON st.id = u.stage_id JOIN studies s ON s.id = st.study_id"
              " LEFT JOIN histories h ON h.id = u.history_id WHERE u.job_id = ?");
  q.bind(1, id);
  std::vector<JobUse> out;
  while (q.step())
    out.push_back({q.text(0), q.int64(1), q.text(2), q.text(3), q.opt_int64(4), q.text(5)});
  return out;
}

std::vector<AttemptSummary> job_attempts(Db& db, std::int64_t id) {
  Statement q(db,
              "SELECT number, state, reason, exit_code, started_at, ended_at, work_dir,"
              " resume_from, message FROM attempts WHERE job_id = ? ORDER BY number");
  q.bind(1, id);
  std::vector<AttemptSummary> out;
  while (q.step())
    out.push_back({q.int64(0), q.text(1), q.opt_text(2), q.opt_int64(3), q.text(4), q.opt_text(5),
                   q.text(6), q.opt_text(7), q.opt_text(8)});
  return out;
}

std::optional<ResultSummary> job_result(Db& db, std::int64_t id) {
  Statement q(db,
              "SELECT status, classification, phi, pressure, z, floater_fraction, steps,"
              " wall_time, message FROM results WHERE job_id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return ResultSummary{q.text(0),     q.opt_text(1),  q.opt_real(2), q.opt_real(3), q.opt_real(4),
                       q.opt_real(5), q.opt_int64(6), q.opt_real(7), q.opt_text(8)};
}

}  // namespace jamlab::orch
