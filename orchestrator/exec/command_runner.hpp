#pragma once
// Runs external commands (sbatch, scontrol, squeue, sacct, scancel) and captures their output.
// An interface so that the Slurm executor can be tested with scripted answers, then against a
// real Slurm with ProcessRunner.
#include <string>
#include <vector>

namespace jamlab::orch {

struct CommandResult {
  int exit_code = 0;  // 127: could not be started; 124: killed after the timeout
  std::string out, err;
};

class CommandRunner {
 public:
  virtual ~CommandRunner() = default;
  // argv[0] is looked up in PATH.
  virtual CommandResult run(const std::vector<std::string>& argv) = 0;
};

// fork + execvp; stdin is /dev/null. A command still running after timeout_s [s] is killed:
// a hung slurmctld must not hang the orchestrator.
class ProcessRunner : public CommandRunner {
 public:
  explicit ProcessRunner(double timeout_s = 120) : timeout_s_(timeout_s) {}
  CommandResult run(const std::vector<std::string>& argv) override;

 private:
  double timeout_s_;
};

// The command line as a shell would read it (for logs and messages).
std::string shell_quote(const std::vector<std::string>& argv);

}  // namespace jamlab::orch
