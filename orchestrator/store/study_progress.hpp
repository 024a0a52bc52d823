#pragma once
// How far a study has got, for the progress bar, the progress line and the ETA: its jobs by
// outcome, and how long an attempt takes.
#include <cstdint>
#include <optional>

#include "db/db.hpp"

namespace jamlab::orch {

struct JobTally {
  int total = 0, done = 0;
  // Failed jobs, less the failed branched probes that a job from scratch replaced.
  int failed = 0;
};

class StudyProgress {
 public:
  explicit StudyProgress(Db& db) : db_(db) {}
  JobTally jobs(std::int64_t study_id);
  // The mean duration of the attempts that succeeded [s]; nullopt before the first.
  std::optional<double> mean_attempt_s();

 private:
  Db& db_;
};

}  // namespace jamlab::orch
