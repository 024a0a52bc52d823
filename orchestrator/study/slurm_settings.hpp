#pragma once
// How attempts are submitted to Slurm: the study's "execution.slurm" object, overridden by
// `jamlab run` options (--partition, --time-limit, --cpus-per-task, --sbatch-arg,
// --array-limit, --signal-lead).
#include <optional>
#include <string>
#include <vector>

namespace jamlab::orch {

struct SlurmSettings {
  std::string partition;                 // empty: the cluster's default partition
  std::string time_limit;                // sbatch --time (Slurm format); empty: partition default
  std::optional<int> cpus_per_task;      // threads per worker; default execution.threads_per_worker
  std::vector<std::string> sbatch_args;  // extra sbatch arguments, e.g. "--account=phys"
  int array_limit = 0;                   // %K: array tasks running at once; 0: no throttle
  // USR1 reaches the worker this long [s] before the time limit: enough to write a checkpoint.
  // Slurm checks time limits about every 30 s, so the signal may come up to that much earlier.
  int signal_lead_s = 120;
};

// Slurm time formats (sbatch --time): "M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S" ->
// seconds; throws std::invalid_argument naming the text.
double parse_slurm_time_s(const std::string& text);

}  // namespace jamlab::orch
