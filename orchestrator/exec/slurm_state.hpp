#pragma once
// Slurm job states as jamlab reads them (the names of `scontrol show job`, squeue and sacct).
#include <string>

namespace jamlab::orch {

enum class SlurmPhase {
  waiting,   // PENDING, RUNNING, COMPLETING, SUSPENDED, REQUEUED, ...: not over yet
  terminal,  // COMPLETED, FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, BOOT_FAIL, ...
};

// "CANCELLED by 0" (sacct) and "CANCELLED+" (truncated) name the same state as "CANCELLED".
std::string normalize_slurm_state(const std::string& state);

// Unknown names count as waiting: a newer Slurm's state is not mistaken for an ending.
SlurmPhase slurm_phase(const std::string& state);

}  // namespace jamlab::orch
