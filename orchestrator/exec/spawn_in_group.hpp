#pragma once
// posix_spawn of a worker into a process group of its own, so that a Ctrl-C at the terminal
// reaches only the orchestrator and a timeout can kill the worker's whole group. Shared by the
// local executor's workers and its spares.
#include <spawn.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace jamlab::orch {

// Starts args[0] with `args` and the current environment after the file actions `fa`;
// returns posix_spawn's error code (0 on success) and sets `pid`.
int spawn_in_group(const std::vector<std::string>& args, const posix_spawn_file_actions_t& fa,
                   pid_t& pid);

}  // namespace jamlab::orch
