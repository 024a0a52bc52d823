#pragma once
// How attempts run: the scheduler decides what runs, an Executor decides where and how.
// Implementations: LocalExecutor (child processes), DryRunExecutor (prints what it would do),
// FakeExecutor (tests/orchestrator: scripted outcomes, simulated time). A batch executor (Slurm)
// fits the same shape: launch returns an external id, wait polls the queue, reattach finds a job
// from a previous orchestrator by that id, and yield asks jobs to checkpoint before stopping.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "store/attempt_record.hpp"

namespace jamlab::orch {

struct LaunchRequest {
  std::int64_t attempt_id = 0;
  std::string job_hash;
  int attempt_number = 1;
  std::filesystem::path job_file;  // job.json, already written atomically
  std::filesystem::path work_dir;  // the worker's --out; result.json appears here
  int threads = 1;
  double timeout_s = 0;  // 0: none
  double hang_s = 0;     // kill when the heartbeat file has not changed for this long; 0: never
  std::optional<std::filesystem::path> resume_checkpoint;
};

struct Completion {
  std::int64_t attempt_id = 0;
  std::optional<int> exit_code;  // nullopt: unknown (a re-attached process) or signalled
  std::optional<int> signal;
  bool timed_out = false;
  bool hung = false;  // killed: no progress (heartbeat) for the hang time
  std::string message;
  // A batch system's terminal state (COMPLETED, FAILED, TIMEOUT, ...; "unknown" when it no
  // longer knows the job); empty for local processes. judge_attempt reads it.
  std::string batch_state;
};

enum class Reattach { adopted, gone };

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  virtual LaunchInfo launch(const LaunchRequest& request) = 0;
  // Submits what launch() deferred, together (one Slurm job array); returns each attempt's
  // launch. Throws when the batch system refuses the submission.
  virtual std::vector<std::pair<std::int64_t, LaunchInfo>> flush() { return {}; }
  // Waits up to `timeout` for attempts to finish; returns those that did (maybe none).
  virtual std::vector<Completion> wait(std::chrono::milliseconds timeout) = 0;
  // Takes over an attempt a dead orchestrator left running, if it still runs.
  virtual Reattach reattach(const AttemptRecord& attempt) = 0;
  // After reattach() adopted an attempt whose launch was never recorded (the orchestrator
  // died between submitting and recording): what the executor found, to be recorded now.
  virtual std::optional<LaunchInfo> found_launch(std::int64_t /*attempt_id*/) const {
    return std::nullopt;
  }
  // Stops an attempt; it is not reported by wait() afterwards.
  virtual void cancel(std::int64_t attempt_id) = 0;
  // Asks a running attempt to checkpoint and stop (the worker's SIGUSR1: exit 5, status
  // yielded); wait() then reports it as usual. False where this executor cannot ask, and the
  // caller cancels instead.
  virtual bool request_yield(std::int64_t /*attempt_id*/) { return false; }
  virtual int running() const = 0;
  // Whether launch actually runs anything (false for dry runs).
  virtual bool executes() const { return true; }
};

}  // namespace jamlab::orch
