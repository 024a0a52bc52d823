#pragma once
// Exit codes of jamlab-worker (docs/worker-contract.md).
namespace jamlab {
enum ExitCode : int {
  kExitOk = 0,        // converged or not_converged: result.json is complete
  kExitBadInput = 2,  // the message names the field and the value
  kExitUnstable = 3,  // result.json has status unstable, the step and the cause
  kExitInternal = 4,  // a bug or an environment failure (disk full, ...)
  kExitYielded = 5,   // SIGUSR1: checkpoint written, continue from it
};
}  // namespace jamlab
