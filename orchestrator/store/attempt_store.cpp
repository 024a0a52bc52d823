#include "store/attempt_store.hpp"

#include "store/store.hpp"

namespace jamlab::orch {

AttemptStore Store::attempt_store() {
  return AttemptStore(db_);
}

std::optional<AttemptRow> AttemptStore::find(std::int64_t attempt_id) {
  Statement q(db_, "SELECT job_id, work_dir, state FROM attempts WHERE id=?");
  q.bind(1, attempt_id);
  if (!q.step()) return std::nullopt;
  return AttemptRow{q.int64(0), q.text(1), q.text(2)};
}

void AttemptStore::adopt(std::int64_t attempt_id, std::optional<std::int64_t> session_id) {
  Statement(db_, "UPDATE attempts SET session_id=? WHERE id=?")
      .bind(1, session_id)
      .bind(2, attempt_id)
      .run();
}

JobLine AttemptStore::job_line(std::int64_t job_id) {
  Statement q(db_,
              "SELECT j.hash, j.spec, j.attempts, j.state,"
              " (SELECT h.id || ' ' || h.label FROM job_uses u JOIN histories h"
              "  ON h.id = u.history_id WHERE u.job_id = j.id ORDER BY u.rowid LIMIT 1)"
              " FROM jobs j WHERE j.id=?");
  q.bind(1, job_id);
  q.step();
  return {q.text(0), nlohmann::json::parse(q.text(1)), q.int64(2), q.text(3), q.opt_text(4)};
}

}  // namespace jamlab::orch
