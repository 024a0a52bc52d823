#include "store/cleanup_candidates.hpp"

namespace jamlab::orch {

std::set<std::int64_t> jobs_only_superseded_versions_use(Db& db) {
  Statement q(db,
              "SELECT DISTINCT u.job_id FROM job_uses u JOIN stages st ON st.id = u.stage_id"
              " JOIN studies s ON s.id = st.study_id"
              " WHERE s.version < (SELECT MAX(version) FROM studies WHERE name = s.name)"
              " AND u.job_id NOT IN (SELECT u2.job_id FROM job_uses u2"
              "  JOIN stages st2 ON st2.id = u2.stage_id JOIN studies s2 ON s2.id = st2.study_id"
              "  WHERE s2.version = (SELECT MAX(version) FROM studies WHERE name = s2.name))");
  std::set<std::int64_t> out;
  while (q.step()) out.insert(q.int64(0));
  return out;
}

std::vector<DoneJobAttempt> attempts_of_done_jobs(Db& db) {
  Statement q(db,
              "SELECT a.job_id, a.work_dir, a.id = r.attempt_id FROM attempts a"
              " JOIN jobs j ON j.id = a.job_id LEFT JOIN results r ON r.job_id = a.job_id"
              " WHERE j.state = 'done'");
  std::vector<DoneJobAttempt> out;
  while (q.step()) out.push_back({q.int64(0), q.text(1), q.int64(2) != 0});
  return out;
}

}  // namespace jamlab::orch
