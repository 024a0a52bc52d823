#pragma once
// `jamlab retry`: failed jobs back to pending with a fresh retry budget, each with its
// job.retry event.
#include <cstdint>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

// Every failed job, by id.
std::vector<std::int64_t> failed_job_ids(Db& db);

struct RetrySkipped {
  std::int64_t job = 0;
  std::string state;  // what it is instead of failed
};

struct RetryOutcome {
  int queued = 0;
  std::vector<RetrySkipped> skipped;  // jobs that were not failed, left as they are
};

// In one transaction of its own, so that either all of `ids` that are failed are queued again
// with their events, or none is: the next run gives each execution.max_attempts tries again.
RetryOutcome retry_failed_jobs(Db& db, const std::vector<std::int64_t>& ids);

}  // namespace jamlab::orch
