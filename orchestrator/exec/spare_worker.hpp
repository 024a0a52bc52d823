#pragma once
// A worker process started before its job (`jamlab-worker --spare`, engine/worker/spare.hpp):
// the local executor keeps one loading while another job runs and hands it the next job over
// a socket, so that a job's start no longer waits for a process to load (most of the
// orchestrator's overhead on short jobs).
//
// A spare is only used once it has said it is ready and while the environment is the one it
// was started with (tests and users change variables such as JAMLAB_HEARTBEAT_S between
// jobs); otherwise it is dropped and the job gets a process of its own as before. A worker
// that ends without saying it is ready does not speak the protocol (a stand-in script): the
// executor then stops making spares.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jamlab::orch {

class SpareWorker {
 public:
  // A spare of `worker` in a process group of its own, stdout and stderr on /dev/null until
  // it gets a job; nothing when it cannot be started.
  static std::optional<SpareWorker> start(const std::filesystem::path& worker);
  SpareWorker(SpareWorker&& o) noexcept;
  SpareWorker& operator=(SpareWorker&& o) noexcept;
  SpareWorker(const SpareWorker&) = delete;
  ~SpareWorker();  // a spare never handed a job is killed and reaped

  pid_t pid() const { return pid_; }
  // Hands it the command line `args` (after the program name) with stdout and stderr
  // appended to `out` and `err`; waits up to `ready_s` for it to finish loading. Returns its
  // pid, now the job's worker, or -1 when it cannot take the job (it is then dropped).
  pid_t hand(const std::vector<std::string>& args, const std::string& out, const std::string& err,
             double ready_s = 2.0);
  // True once hand() found that the worker ended without saying it was ready.
  bool refused() const { return refused_; }

 private:
  SpareWorker(pid_t pid, int sock, std::vector<std::string> env)
      : pid_(pid), sock_(sock), env_(std::move(env)) {}
  void drop();
  pid_t pid_ = -1;
  int sock_ = -1;
  std::vector<std::string> env_;  // the environment it was started with
  bool refused_ = false;
};

}  // namespace jamlab::orch
