#pragma once
// What `jamlab clean` may delete: the run files of jobs no current study version uses, and
// the attempts of done jobs whose result came from another attempt.
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

// Jobs that only superseded study versions use: their checkpoints and logs may go, the
// packing and the result stay.
std::set<std::int64_t> jobs_only_superseded_versions_use(Db& db);

struct DoneJobAttempt {
  std::int64_t job = 0;
  std::string work_dir;
  bool kept = false;  // the attempt whose result the job keeps
};

// Every attempt of every done job: a cancelled, failed or yielded try is of no further use
// once the job is done.
std::vector<DoneJobAttempt> attempts_of_done_jobs(Db& db);

}  // namespace jamlab::orch
