#pragma once
// Exit codes of jamlab-worker (docs/worker-contract.md).
#include <optional>

namespace jamlab::contract {

enum class ExitCode : int {
  ok = 0,         // converged or not_converged: result.json is complete
  bad_input = 2,  // the message names the field and the value
  unstable = 3,   // result.json has status unstable, the step and the cause
  internal = 4,   // a bug or an environment failure (disk full, ...)
  yielded = 5,    // SIGUSR1: checkpoint written, continue from it
};

constexpr int code(ExitCode e) {
  return static_cast<int>(e);
}

// The contract's meaning of a process exit status; none for 1, signals and the like.
constexpr std::optional<ExitCode> exit_code_of(int status) {
  switch (status) {
    case 0:
      return ExitCode::ok;
    case 2:
      return ExitCode::bad_input;
    case 3:
      return ExitCode::unstable;
    case 4:
      return ExitCode::internal;
    case 5:
      return ExitCode::yielded;
    default:
      return std::nullopt;
  }
}

}  // namespace jamlab::contract
