#pragma once
#include <map>
#include <optional>
#include <string>

#include "exec/executor.hpp"
#include "exec/spare_worker.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

// Runs `jamlab-worker run job.json --out DIR --threads T` as child processes on this host.
// Each worker gets its own process group, so a Ctrl-C at the terminal reaches only the
// orchestrator, which then decides what happens to the workers. With `spares`, the next
// worker is started while a job runs and waits for its job (spare_worker.hpp).
class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(std::filesystem::path worker, bool spares = false,
                         const Clock& clock = system_clock());
  ~LocalExecutor() override;
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;
  std::string name() const override { return "local"; }
  LaunchInfo launch(const LaunchRequest& request) override;
  std::vector<Completion> wait(std::chrono::milliseconds timeout) override;
  Reattach reattach(const AttemptRecord& attempt) override;
  void cancel(std::int64_t attempt_id) override;
  bool request_yield(std::int64_t attempt_id) override;
  int running() const override { return static_cast<int>(procs_.size()); }
  // The spare waiting for the next job, if any.
  std::optional<std::int64_t> spare_pid() const {
    return spare_ ? std::optional<std::int64_t>(spare_->pid()) : std::nullopt;
  }

 private:
  struct Proc {
    std::int64_t pid = 0;
    double started = 0;
    double timeout_s = 0;
    bool adopted = false;  // not our child: no exit status, poll /proc instead
    std::filesystem::path work_dir;
    double hang_s = 0;
    std::string beat;       // the heartbeat file's content when last read
    double progressed = 0;  // when it last changed (or the process started or was adopted)
    double next_look = 0;   // the heartbeat file is read about once a second
    int pidfd = -1;         // readable once the process ends; -1 where the kernel has none
  };
  void forget(std::map<std::int64_t, Proc>::iterator it);
  // The reason to kill a worker whose heartbeat stopped changing, or "" while it progresses.
  std::string hang_check(Proc& p, double now);
  std::vector<Completion> poll_once();
  std::filesystem::path worker_;
  std::map<std::int64_t, Proc> procs_;
  bool spares_;
  const Clock& clock_;
  std::optional<SpareWorker> spare_;
};

// The worker's heartbeat file (docs/worker-contract.md, Progress); "" when there is none.
std::string read_heartbeat(const std::filesystem::path& work_dir);

// True while pid is a live (not zombie) process whose command line mentions `needle`:
// a recorded pid may have been reused by an unrelated process since.
bool process_alive(std::int64_t pid, const std::string& needle);

// True while pid is a live worker of the attempt directory `dir`: its command line names the
// directory, or, for a job run by a spare (whose command line names no job), its stdout or
// stderr file lies in it.
bool worker_alive(std::int64_t pid, const std::filesystem::path& dir);

// A live worker of the attempt directory `dir`, if any (an attempt whose pid was never
// recorded because the orchestrator died between launching it and recording the launch).
std::optional<std::int64_t> find_worker(const std::filesystem::path& dir);

}  // namespace jamlab::orch
