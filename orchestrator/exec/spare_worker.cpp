#include "exec/spare_worker.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "exec/spawn_in_group.hpp"

extern char** environ;

namespace jamlab::orch {

namespace {

std::vector<std::string> environment() {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) env.emplace_back(*e);
  return env;
}

}  // namespace

std::optional<SpareWorker> SpareWorker::start(const std::filesystem::path& worker) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return std::nullopt;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, sv[1], 0);  // the copy loses close-on-exec
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = spawn_in_group({worker.string(), "--spare"}, fa, pid);
  posix_spawn_file_actions_destroy(&fa);
  ::close(sv[1]);
  if (rc != 0) {
    ::close(sv[0]);
    return std::nullopt;
  }
  return SpareWorker(pid, sv[0], environment());
}

SpareWorker::SpareWorker(SpareWorker&& o) noexcept
    : pid_(o.pid_), sock_(o.sock_), env_(std::move(o.env_)), refused_(o.refused_) {
  o.pid_ = -1;
  o.sock_ = -1;
}

SpareWorker& SpareWorker::operator=(SpareWorker&& o) noexcept {
  if (this != &o) {
    drop();
    pid_ = o.pid_, sock_ = o.sock_, env_ = std::move(o.env_), refused_ = o.refused_;
    o.pid_ = -1;
    o.sock_ = -1;
  }
  return *this;
}

SpareWorker::~SpareWorker() {
  drop();
}

void SpareWorker::drop() {
  if (sock_ >= 0) ::close(sock_);
  sock_ = -1;
  if (pid_ > 0) {
    ::kill(-pid_, SIGKILL);  // it has written nothing yet
    ::waitpid(pid_, nullptr, 0);
  }
  pid_ = -1;
}

pid_t SpareWorker::hand(const std::vector<std::string>& args, const std::string& out,
                        const std::string& err, double ready_s) {
  if (pid_ <= 0 || environment() != env_) {
    drop();
    return -1;
  }
  pollfd p{sock_, POLLIN, 0};
  char ready = 0;
  int rc;
  do rc = ::poll(&p, 1, static_cast<int>(ready_s * 1000));
  while (rc < 0 && errno == EINTR);
  ssize_t got = rc > 0 ? ::read(sock_, &ready, 1) : -1;
  if (got != 1 || ready != 'R') {
    refused_ = got == 0;  // it closed the socket: ended without taking part
    drop();
    return -1;
  }
  std::string msg;
  for (const std::string* s : {&out, &err}) msg.append(*s).push_back('\0');
  for (const auto& a : args) msg.append(a).push_back('\0');
  for (std::size_t at = 0; at < msg.size();) {
    const ssize_t w = ::send(sock_, msg.data() + at, msg.size() - at, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      drop();
      return -1;
    }
    at += static_cast<std::size_t>(w);
  }
  ::close(sock_);  // end of input: the spare starts the job
  sock_ = -1;
  const pid_t pid = pid_;
  pid_ = -1;  // the job's now: no longer ours to kill
  return pid;
}

}  // namespace jamlab::orch
