#include "exec/slurm_state.hpp"

#include <set>

namespace jamlab::orch {

std::string normalize_slurm_state(const std::string& state) {
  std::string s = state.substr(0, state.find(' '));
  while (!s.empty() && s.back() == '+') s.pop_back();
  return s;
}

SlurmPhase slurm_phase(const std::string& state) {
  // From Slurm's job state codes; PREEMPTED, DEADLINE and REVOKED end a job too (without
  // requeueing, which shows as REQUEUED or PENDING instead).
  static const std::set<std::string> terminal = {
      "COMPLETED", "FAILED",    "CANCELLED", "TIMEOUT",   "OUT_OF_MEMORY",
      "NODE_FAIL", "BOOT_FAIL", "DEADLINE",  "PREEMPTED", "REVOKED"};
  return terminal.count(normalize_slurm_state(state)) ? SlurmPhase::terminal : SlurmPhase::waiting;
}

}  // namespace jamlab::orch
