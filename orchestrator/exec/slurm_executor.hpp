#pragma once
// Hands attempts to Slurm. launch() queues, flush() submits everything queued as one job
// array (throttled by %K), wait() polls `scontrol show job` (finished jobs stay there for
// MinJobAge), then sacct, then `sacct -c` (jobcomp); a job none of them knows is "unknown"
// until its result file settles it. The worker writes into the attempt's directory, which
// must be on a file system the compute nodes share with this host.
#include <map>
#include <memory>
#include <stdexcept>

#include "exec/command_runner.hpp"
#include "exec/executor.hpp"
#include "exec/slurm_commands.hpp"
#include "study/slurm_settings.hpp"

namespace jamlab::orch {

struct SlurmExecutorOptions {
  SlurmSettings slurm;
  std::filesystem::path worker;        // absolute, as the compute nodes see it
  std::filesystem::path script_dir;    // batch scripts, manifests, Slurm's logs (shared)
  std::string name_prefix = "jamlab";  // job names: PREFIX-TAG
  int threads = 1;                     // execution.threads_per_worker; cpus_per_task wins
  double poll_s = 5;                   // queries at most this often [s]
  // A job that no Slurm command knows any more and that left no result is failed as
  // "unknown" after this long [s] (a result file may lag on a shared file system).
  double unknown_timeout_s = 300;
  int submit_tries = 3;       // sbatch calls before giving up
  double submit_retry_s = 2;  // waits 1x, 2x, ... this between them [s]
};

// sbatch refused a submission every time (or the batch script could not be written).
class SlurmSubmitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SlurmExecutor : public Executor {
 public:
  SlurmExecutor(SlurmExecutorOptions options, std::unique_ptr<CommandRunner> runner);
  std::string name() const override { return "slurm"; }
  LaunchInfo launch(const LaunchRequest& request) override;
  std::vector<std::pair<std::int64_t, LaunchInfo>> flush() override;
  std::vector<Completion> wait(std::chrono::milliseconds timeout) override;
  Reattach reattach(const AttemptRecord& attempt) override;
  std::optional<LaunchInfo> found_launch(std::int64_t attempt_id) const override;
  void cancel(std::int64_t attempt_id) override;
  int running() const override { return static_cast<int>(tasks_.size() + queued_.size()); }

  // What the tests look at: every sbatch command line, in order.
  std::vector<std::vector<std::string>> submissions;

 private:
  struct Task {
    std::filesystem::path work_dir;
    std::string job_id;        // the array job (or the job submitted alone)
    std::optional<int> index;  // array index
    std::string raw_job_id;    // the task's own JobId once seen (`sacct -c` knows only that)
    double unknown_since = 0;  // 0: Slurm knows it
  };
  std::vector<Completion> poll();
  // Runs sbatch until it hands back a job id (or a job by this name turns up); throws
  // SlurmSubmitError after opt_.submit_tries refusals.
  std::string submit(const std::vector<std::string>& argv, const std::string& name);
  // Starts tracking the attempts of a submitted batch; their launch records.
  std::vector<std::pair<std::int64_t, LaunchInfo>> track(const std::vector<LaunchRequest>& batch,
                                                         const std::string& job_id);
  // query() for every tracked task.
  std::vector<SlurmJobRecord> query_tasks();
  // Whether task t has ended, by its record `found` (null: no Slurm command knows it) or else
  // by its result file; fills c when it has. Updates what t remembers of Slurm.
  bool settled(Task& t, const SlurmJobRecord* found, double now, Completion& c);
  // The job (array) id of the job with this name (names are unique per submission).
  std::optional<std::string> job_named(const std::string& job_name);
  // Records for the given jobs from scontrol, then sacct, then sacct -c.
  std::vector<SlurmJobRecord> query(const std::vector<std::string>& job_ids,
                                    const std::vector<std::string>& raw_ids);
  SlurmExecutorOptions opt_;
  std::unique_ptr<CommandRunner> runner_;
  std::vector<LaunchRequest> queued_;
  std::map<std::int64_t, Task> tasks_;
  std::map<std::int64_t, LaunchInfo> found_;
  double last_poll_ = 0;
  int batches_ = 0;
};

}  // namespace jamlab::orch
