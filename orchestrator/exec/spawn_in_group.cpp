#include "exec/spawn_in_group.hpp"

extern char** environ;

namespace jamlab::orch {

int spawn_in_group(const std::vector<std::string>& args, const posix_spawn_file_actions_t& fa,
                   pid_t& pid) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = ::posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  return rc;
}

}  // namespace jamlab::orch
