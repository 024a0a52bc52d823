#pragma once
// The text side of Slurm: building sbatch command lines and reading what sbatch, scontrol,
// squeue and sacct print. Pure functions, tested on captured output (tests/orchestrator/
// test_slurm_commands.cpp) so that they run where no Slurm is installed.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jamlab::orch {

// One job as Slurm reports it. For an array task, job_id is the array job's id and `tasks`
// its task index; the pending remainder of an array ("ArrayTaskId=4-9%2") lists every index.
struct SlurmJobRecord {
  std::string job_id;            // the array job id, or the job id of a job submitted alone
  std::vector<int> tasks;        // empty: not an array task
  std::string raw_job_id;        // JobId= of this record (an array task's own id)
  std::string state;             // normalized (CANCELLED, not "CANCELLED by 0")
  std::string reason;            // why pending, or how it ended
  std::optional<int> exit_code;  // ExitCode=A:B: A when B (the signal) is 0
  std::optional<int> signal;     // B when not 0
};

// "JOB" or "JOB_INDEX": what jamlab records as the attempt's external id.
std::string slurm_external_id(const std::string& job_id, std::optional<int> index);
// The inverse; throws std::invalid_argument naming the text.
std::pair<std::string, std::optional<int>> parse_external_id(const std::string& id);

// `sbatch --parsable` prints "JOBID" or "JOBID;CLUSTER"; throws naming the output otherwise.
std::string parse_sbatch_output(const std::string& out);

// `scontrol show job -o [ID]`: one job per line, Key=Value separated by spaces (values may
// contain spaces: a field starts only where a known-looking Key= does).
std::vector<SlurmJobRecord> parse_scontrol_jobs(const std::string& out);

// `sacct -n -P -o JobID,State,ExitCode` (also `sacct -c`): "12_3|COMPLETED|0:0"; job steps
// ("12.batch") are skipped.
std::vector<SlurmJobRecord> parse_sacct(const std::string& out);

// "4", "2-5", "1,3,7-9%2" -> indices; throws std::invalid_argument naming the text.
std::vector<int> parse_task_list(const std::string& text);

struct SbatchRequest {
  std::string job_name;
  std::filesystem::path script;
  std::filesystem::path chdir;   // the shared directory the batch scripts live in
  std::filesystem::path output;  // Slurm's own log of the batch shell (%a, %j allowed)
  int tasks = 1;                 // > 1: a job array 0..tasks-1
  int array_limit = 0;           // %K: array tasks running at once; 0: no limit
  int cpus_per_task = 1;
  int signal_lead_s = 0;           // --signal=B:USR1@N; 0: none
  std::string partition;           // empty: the cluster's default
  std::string time_limit;          // empty: the partition's default
  std::vector<std::string> extra;  // passed as they are, before the script
};
std::vector<std::string> sbatch_argv(const SbatchRequest& r);

}  // namespace jamlab::orch
