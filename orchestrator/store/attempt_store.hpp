#pragma once
// The attempts as the scheduler's loop follows them (table attempts): the job and directory
// of an attempt that ended, the session that watches it, and how its job is named in the log.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "db/db.hpp"

namespace jamlab::orch {

struct AttemptRow {
  std::int64_t job_id = 0;
  std::filesystem::path work_dir;
  std::string state;
};

// What the log line of an ended attempt says about its job.
struct JobLine {
  std::string hash;
  nlohmann::json spec;
  std::int64_t attempts = 0;
  std::string state;
  std::optional<std::string> history;  // "id label" of the first history that uses the job
};

class AttemptStore {
 public:
  explicit AttemptStore(Db& db) : db_(db) {}
  std::optional<AttemptRow> find(std::int64_t attempt_id);
  // A running attempt found again after a restart is watched by this session from now on.
  void adopt(std::int64_t attempt_id, std::optional<std::int64_t> session_id);
  JobLine job_line(std::int64_t job_id);

 private:
  Db& db_;
};

}  // namespace jamlab::orch
