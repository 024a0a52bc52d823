#pragma once
// What the database keeps about where an attempt runs: written when an executor launches it,
// read back by the next orchestrator to find it again (Executor::reattach).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace jamlab::orch {

struct LaunchInfo {
  std::string host;
  std::optional<std::int64_t> pid;
  std::string external_id;         // batch system job id ("JOB" or "ARRAYJOB_INDEX"); empty locally
  std::optional<int> array_index;  // the attempt's task in its job array
  // Queued by launch(), submitted by the next flush() (batch executors submit arrays).
  bool deferred = false;
};

// What a previous orchestrator recorded about an attempt it left running.
struct AttemptRecord {
  std::int64_t attempt_id = 0;
  std::string job_hash;
  int number = 1;
  std::string executor;
  std::string host;
  std::optional<std::int64_t> pid;
  std::string external_id;
  std::filesystem::path work_dir;
  double started_at = 0;  // epoch seconds
  double timeout_s = 0;
  double hang_s = 0;
};

}  // namespace jamlab::orch
