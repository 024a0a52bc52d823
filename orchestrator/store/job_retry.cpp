#include "store/job_retry.hpp"

#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

std::vector<std::int64_t> failed_job_ids(Db& db) {
  Statement q(db, "SELECT id FROM jobs WHERE state = 'failed' ORDER BY id");
  std::vector<std::int64_t> ids;
  while (q.step()) ids.push_back(q.int64(0));
  return ids;
}

RetryOutcome retry_failed_jobs(Db& db, const std::vector<std::int64_t>& ids) {
  RetryOutcome outcome;
  Store store(db);
  Transaction tx(db);
  for (std::int64_t id : ids) {
    Statement s(db, "SELECT state, failure_reason FROM jobs WHERE id = ?");
    s.bind(1, id);
    s.step();
    if (s.text(0) != "failed") {
      outcome.skipped.push_back({id, s.text(0)});
      continue;
    }
    Statement(db,
              "UPDATE jobs SET state = 'pending', failures = 0, failure_reason = NULL,"
              " updated_at = ? WHERE id = ?")
        .bind(1, now_iso())
        .bind(2, id)
        .run();
    store.event("job.retry", {{"was", s.opt_text(1).value_or("")}}, {.job = id});
    ++outcome.queued;
  }
  tx.commit();
  return outcome;
}

}  // namespace jamlab::orch
