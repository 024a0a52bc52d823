#pragma once
// The event loop of `jamlab run`. Each event (an attempt ended, a restart found an attempt)
// is handled in one transaction: the attempt's end, the job's new state, the ingested result,
// the controllers' reactions and their events commit together or not at all. Nothing is
// acted upon before it is persisted, so a process killed at any point restarts into the same
// state: that is the whole recovery story.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "control/stage_controller.hpp"
#include "db/db.hpp"
#include "exec/attempt_verdict.hpp"
#include "exec/executor.hpp"
#include "sched/progress.hpp"
#include "store/store.hpp"
#include "study/study.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

// A session on another host whose heartbeat is older than this [s] is taken as dead.
inline constexpr double kStaleSessionS = 60;

// Whether the orchestrator of a session row still runs, the one test the scheduler (before it
// takes a database over) and the commands (before they migrate one) share: on this host its
// pid must still be a jamlab; on another its heartbeat must be younger than stale_after_s.
bool orchestrator_alive(const std::string& host, std::int64_t pid, double heartbeat_age_s,
                        const std::string& this_host, double stale_after_s);

struct SchedulerOptions {
  int slots = 1;                   // workers at once (--jobs)
  std::filesystem::path runs_dir;  // attempt directories live below
  bool allow_new_version = false;
  std::string command;  // recorded in sessions
  std::string host;     // this session's identity; tests override them
  std::int64_t pid = 0;
  double heartbeat_s = 5;
  double stale_after_s = kStaleSessionS;  // another host's session with an older beat is dead
  std::chrono::milliseconds poll{100};
  // Asked after each handled attempt with the count so far; true stops the run at once, as if
  // the process were killed (no session end, attempts left running). Crash tests inject it.
  std::function<bool(int handled)> stop_dead_after;
  // Signals received (SIGINT, SIGTERM, SIGHUP). The first asks every running worker to
  // checkpoint and stop and waits for them (their attempts end yielded, and the next run
  // resumes them); the second stops the workers at once (attempts cancelled).
  const std::atomic<int>* interrupt = nullptr;
  double yield_grace_s = 300;  // after the first signal, then the workers are stopped
  Progress* progress = nullptr;
  // Without a progress bar (no terminal: a log file, nohup, Slurm), a progress line with the
  // ETA this often [s]; 0 turns it off.
  double progress_every_s = 30;
  std::string worker_sha;        // the worker binary's SHA-256, recorded with each attempt
  const Clock* clock = nullptr;  // what staleness, heartbeats and grace are timed by; null: system
};

struct RunSummary {
  bool finished = false;
  bool interrupted = false;
  int handled = 0;  // attempts ended in this session
  int jobs_total = 0, jobs_done = 0, jobs_failed = 0;
};

// Another orchestrator is working on the database.
class DatabaseBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The runs directory cannot take another attempt (full, read-only): the run stops, resumable.
class StorageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Attempts on record run under another executor (Slurm jobs, seen from --executor local):
// resolving them here would requeue jobs that still run there.
class ExecutorMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Scheduler {
 public:
  Scheduler(Db& db, const Study& study, Executor& executor, SchedulerOptions options);
  RunSummary run();
  // Dry run: what would start now; records nothing.
  int plan();

 private:
  // What the executor needs to start one attempt of `job` in `dir` (the run and the dry run).
  LaunchRequest launch_request(const PendingJob& job, std::int64_t attempt_id,
                               const std::filesystem::path& dir) const;
  void open_session();
  void register_study();
  void recover();
  void reconcile_all();
  // Starts the next pending job, if any; true when one was started or failed before it.
  bool launch_next();
  // An attempt recorded as running, before its worker starts.
  struct NewAttempt {
    PendingJob job;
    std::int64_t id = 0;
    std::filesystem::path dir;
    std::optional<std::filesystem::path> resume;  // the checkpoint it continues from
  };
  // Fails the job when it branches from a checkpoint file that is gone; true if it did.
  bool fail_if_start_missing(const PendingJob& job);
  // The checkpoint the job's yielded attempt left, when it is still there.
  std::optional<std::filesystem::path> yield_checkpoint(const PendingJob& job);
  NewAttempt record_attempt(PendingJob job);
  // Writes the job file and launches; on failure gives the attempt up and throws StorageError.
  LaunchInfo start_worker(const NewAttempt& a);
  [[noreturn]] void give_up_launch(const NewAttempt& a, const std::string& why);
  void flush_launches();
  // What run() keeps from one turn of its loop to the next.
  struct RunLoop {
    int handled = 0;  // attempts ended in this session
    double last_beat = 0, last_progress_line = 0;
    bool progress_lines = false;  // log lines, where there is no progress bar
    bool dirty = true;            // the progress bar needs redrawing
    bool yielding = false;        // a signal came: no new launches, the workers are checkpointing
    double yield_asked_at = 0;
  };
  RunLoop start_loop();
  // A signal: the first asks the workers to checkpoint, a second (or the grace running out)
  // cancels them; true when the run must stop now.
  bool handle_interrupt(RunLoop& loop);
  // Launches pending jobs while slots are free; true if any started.
  bool fill_slots();
  // With nothing running: ends the session when no job is left to start; true if it did.
  bool finish_if_no_work();
  // Waits for attempts to end and handles them; true when stop_dead_after says stop.
  bool handle_completions(RunLoop& loop);
  void log_progress_if_due(RunLoop& loop);
  void heartbeat_if_due(RunLoop& loop);
  void handle(const Completion& c);
  void finish_attempt(std::int64_t attempt_id, std::int64_t job_id, const Completion& c,
                      const std::filesystem::path& work_dir);
  bool session_alive(const SessionRow& s);
  double now() const { return (opt_.clock ? *opt_.clock : system_clock()).now(); }
  RunSummary summary();
  void report_progress();
  void log_progress();  // one line, for logs without a terminal
  void cancel_running(const char* why);
  void log_attempt_end(std::int64_t job_id, std::int64_t attempt_id, const Verdict& v);
  double eta_seconds();

  Store store_;
  const Study& study_;
  Executor& executor_;
  SchedulerOptions opt_;
  StudyContext ctx_;
  std::vector<std::unique_ptr<StageController>> controllers_;
  std::map<std::int64_t, double> started_;  // attempt id -> start (for the log line)
};

}  // namespace jamlab::orch
