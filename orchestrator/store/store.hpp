#pragma once
// All reads and writes of the study database go through Store, so the SQL lives in a few
// files and every state change is paired with its event. Callers hold the Transaction; Store
// never commits, so a caller's change and its events land together or not at all.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"
#include "store/attempt_record.hpp"
#include "store/study_records.hpp"

namespace jamlab::orch {

struct EventRefs {
  std::optional<std::int64_t> study, job, attempt, bisection;
};

struct SessionRow {
  std::int64_t id = 0;
  std::string host;
  std::int64_t pid = 0;
  std::string heartbeat_at;
};

struct JobRef {
  std::int64_t id = 0;
  std::string hash;
  std::string state;
  bool created = false;
};

struct PendingJob {
  std::int64_t id = 0;
  std::string hash;
  nlohmann::json spec;
  int attempts = 0;
};

struct RunningAttempt {
  AttemptRecord record;
  std::int64_t job_id = 0;
  std::optional<std::int64_t> session_id;
};

struct ResultRow {
  std::string status;
  std::optional<std::string> classification;
  std::optional<double> phi, pressure, z;
};

// A study whose content differs from the version already in the database.
class StudyConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The stores of single concepts, each in its own header (store/probe_store.hpp, ...).
class ProbeStore;
class AnalysisStore;
class BisectionStore;
class ScalingStore;
class StageJobs;
class AttemptStore;
class StudyProgress;

class Store {
 public:
  explicit Store(Db& db) : db_(db) {}
  // The unit of atomicity the callers hold (see above).
  Transaction transaction() { return Transaction(db_); }
  // The single-concept stores on this database, defined beside each.
  ProbeStore probe_store();
  AnalysisStore analysis_store();
  BisectionStore bisection_store();
  ScalingStore scaling_store();
  StageJobs stage_jobs();
  AttemptStore attempt_store();
  StudyProgress study_progress();
  std::optional<std::int64_t> session() const { return session_; }

  // Event log (event_log.cpp).
  void event(const std::string& kind, const nlohmann::json& detail, const EventRefs& refs = {});

  // Builds, sessions, studies, stages, histories (study_registry.cpp).
  std::int64_t register_build(const std::string& component, const std::string& version,
                              const std::string& commit, const std::string& compiler = "",
                              const std::string& build_type = "", const std::string& flags = "");
  std::int64_t begin_session(std::optional<std::int64_t> build_id, const std::string& host,
                             std::int64_t pid, const std::string& command,
                             const std::string& executor, int slots);
  void heartbeat(const std::vector<std::int64_t>& running_attempts);
  void end_session(std::int64_t id, const std::string& reason);
  std::vector<SessionRow> open_sessions();
  // Returns the study id; throws StudyConflict when the name exists with other content and
  // allow_new_version is false.
  std::int64_t register_study(const StudyRecord& study, bool allow_new_version);
  std::int64_t ensure_stage(std::int64_t study_id, const StageRecord& stage);
  std::string stage_status(std::int64_t stage_id);
  void set_stage_status(std::int64_t stage_id, const std::string& status);
  std::int64_t ensure_history(std::int64_t stage_id, const HistorySpec& h);

  // Jobs and attempts (job_store.cpp).
  JobRef ensure_job(const nlohmann::json& spec, int priority, std::int64_t stage_id,
                    std::optional<std::int64_t> history_id, const std::string& role);
  std::string job_state(std::int64_t job_id);
  // "" when no job has this hash.
  std::string job_state_by_hash(const std::string& hash);
  std::optional<PendingJob> next_pending(std::int64_t study_id);
  std::int64_t start_attempt(const PendingJob& job, const std::string& executor,
                             const std::string& work_dir);
  // The SHA-256 of the worker binary this session's attempts run, recorded with each.
  void set_worker_sha(std::string sha) { worker_sha_ = std::move(sha); }
  void record_launch(std::int64_t attempt_id, const LaunchInfo& info);
  void set_resume_from(std::int64_t attempt_id, const std::string& checkpoint);
  // The work directory of the job's latest attempt when that attempt yielded (its
  // checkpoint-yield.bin is where the next attempt continues); nullopt otherwise.
  std::optional<std::string> yield_checkpoint(std::int64_t job_id);
  std::vector<RunningAttempt> running_attempts();
  void end_attempt(std::int64_t attempt_id, const std::string& state, const std::string& reason,
                   const std::string& message, std::optional<int> exit_code,
                   std::optional<int> signal);
  // Job transitions after an attempt ended.
  void job_done(std::int64_t job_id);
  void job_requeue(std::int64_t job_id, bool count_failure, const std::string& why);
  void job_failed(std::int64_t job_id, const std::string& reason, const std::string& message);
  int job_failures(std::int64_t job_id);
  std::int64_t attempt_job(std::int64_t attempt_id);
  // Jobs left 'running' without a running attempt (cannot happen through Store; repairs a
  // database edited by hand).
  void requeue_orphan_jobs();

  // Results (result_ingest.cpp).
  void ingest_result(std::int64_t job_id, std::int64_t attempt_id, const nlohmann::json& result,
                     const std::string& text);
  std::optional<ResultRow> result(std::int64_t job_id);

 private:
  Db& db_;
  std::optional<std::int64_t> session_;
  std::string worker_sha_;
};

}  // namespace jamlab::orch
