#pragma once
// The jobs of a database as `jamlab jobs` and `jamlab show` list them: one line a job, and
// one job with its uses, attempts and result.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

struct JobListRow {
  std::int64_t id = 0;
  std::string hash_prefix;  // the first 12 digits
  std::string state;
  std::int64_t attempts = 0;
  // Of the job's uses, the lowest history and role (a job shared by several is listed once).
  std::optional<std::int64_t> history;
  std::optional<std::string> role;
  std::optional<double> phi_target;  // protocol.phi of its spec
  std::optional<std::string> result_status, classification;
  std::optional<double> pressure, z;
  std::optional<std::string> failure_reason;
};

// Every job, or those in `state` and/or used by `history`, by id.
std::vector<JobListRow> list_jobs(Db& db, const std::optional<std::string>& state,
                                  const std::optional<std::int64_t>& history);

struct JobHashMatch {
  std::int64_t id = 0;
  std::string hash;
};

// True when a job has this id.
bool job_exists(Db& db, std::int64_t id);
// The first `limit` jobs, by id, whose hash starts with `prefix`.
std::vector<JobHashMatch> jobs_by_hash_prefix(Db& db, const std::string& prefix, int limit);

struct JobDetail {
  std::string hash, state;
  std::int64_t attempts = 0, failures = 0;
  std::optional<std::string> failure_reason;
  nlohmann::json spec;
};

struct JobUse {
  std::string study;
  std::int64_t version = 0;
  std::string stage, role;
  std::optional<std::int64_t> history_id;
  std::string history_label;  // empty without a history
};

struct AttemptSummary {
  std::int64_t number = 0;
  std::string state;
  std::optional<std::string> reason;
  std::optional<std::int64_t> exit_code;
  std::string started_at;
  std::optional<std::string> ended_at;
  std::string work_dir;
  std::optional<std::string> resume_from, message;
};

struct ResultSummary {
  std::string status;
  std::optional<std::string> classification;
  std::optional<double> phi, pressure, z, floater_fraction;
  std::optional<std::int64_t> steps;
  std::optional<double> wall_time;
  std::optional<std::string> message;
};

// The job with this id, which must exist.
JobDetail job_detail(Db& db, std::int64_t id);
std::vector<JobUse> job_uses(Db& db, std::int64_t id);
// Its attempts, by number.
std::vector<AttemptSummary> job_attempts(Db& db, std::int64_t id);
std::optional<ResultSummary> job_result(Db& db, std::int64_t id);

}  // namespace jamlab::orch
