#include "exec/command_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace jamlab::orch {

std::string shell_quote(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    bool plain = !a.empty() && a.find_first_not_of(
                                   "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTU"
                                   "VWXYZ0123456789_-./=:,%@+") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

namespace {

// In the forked child: stdin from /dev/null, stdout and stderr into the pipes, then the
// command; exit 127 when it cannot be started, as a shell would.
[[noreturn]] void exec_child(const std::vector<char*>& args, int out_fd, int err_fd) {
  int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, 0);
  ::dup2(out_fd, 1);
  ::dup2(err_fd, 2);
  ::execvp(args[0], args.data());
  std::string msg = std::string("cannot execute ") + args[0] + ": " + std::strerror(errno);
  (void)!::write(2, msg.data(), msg.size());
  ::_exit(127);
}

// Appends what one readable pipe holds to its sink; closes it (fd = -1) at end of file or on
// an error. Returns false once the pipe is closed.
bool read_some(pollfd& fd, std::string& sink) {
  char buf[4096];
  ssize_t n = ::read(fd.fd, buf, sizeof buf);
  if (n > 0) {
    sink.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  if (n < 0 && errno == EINTR) return true;
  ::close(fd.fd);
  fd.fd = -1;
  return false;
}

// Reads the child's stdout and stderr until both close, or kills it with SIGKILL at the
// deadline. Both pipes are read together: a child filling one while we block on the other
// would never finish. Returns whether it was killed.
bool collect_output(pid_t pid, int out_fd, int err_fd, double timeout_s, CommandResult& r) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  bool killed = false;
  while (open_fds > 0) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    deadline - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
    if (::poll(fds, 2, static_cast<int>(std::min<long long>(left, 1000))) < 0 && errno != EINTR)
      break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      if (!read_some(fds[i], *sinks[i])) --open_fds;
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  return killed;
}

// Waits for the child and turns its end into an exit code: 124 when we killed it at the
// deadline (as timeout(1) reports it), 128 + N for signal N (as a shell reports it).
int reap(pid_t pid, bool killed) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (killed) return 124;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

}  // namespace

CommandResult ProcessRunner::run(const std::vector<std::string>& argv) {
  CommandResult r;
  int out_pipe[2], err_pipe[2];
  if (argv.empty() || ::pipe2(out_pipe, O_CLOEXEC) != 0) return {127, "", "cannot create a pipe"};
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return {127, "", "cannot create a pipe"};
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = ::fork();
  if (pid == 0) exec_child(args, out_pipe[1], err_pipe[1]);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (pid < 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return {127, "", std::string("fork failed: ") + std::strerror(errno)};
  }
  const bool killed = collect_output(pid, out_pipe[0], err_pipe[0], timeout_s_, r);
  r.exit_code = reap(pid, killed);
  return r;
}

}  // namespace jamlab::orch
