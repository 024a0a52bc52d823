#include "exec/local_executor.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "exec/spawn_in_group.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

namespace {

// Whether pid is live and not a zombie (finished, waiting to be reaped by whoever inherited it).
bool running_process(std::int64_t pid) {
  if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM)) return false;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  if (!std::getline(stat, line)) return false;
  auto close = line.rfind(')');
  return !(close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z');
}

bool command_line_mentions(std::int64_t pid, const std::string& needle) {
  std::ifstream cmd(fmt::format("/proc/{}/cmdline", pid), std::ios::binary);
  std::stringstream ss;
  ss << cmd.rdbuf();
  return ss.str().find(needle) != std::string::npos;
}

}  // namespace

bool process_alive(std::int64_t pid, const std::string& needle) {
  return running_process(pid) && (needle.empty() || command_line_mentions(pid, needle));
}

bool worker_alive(std::int64_t pid, const std::filesystem::path& dir) {
  // With a trailing separator: attempt-1 must not match attempt-12.
  const std::string needle = (dir / "").string();
  if (!running_process(pid)) return false;
  if (command_line_mentions(pid, needle)) return true;
  for (int fd : {1, 2}) {
    std::error_code ec;
    auto target = std::filesystem::read_symlink(fmt::format("/proc/{}/fd/{}", pid, fd), ec);
    if (!ec && target.string().find(needle) != std::string::npos) return true;
  }
  return false;
}

std::string read_heartbeat(const std::filesystem::path& work_dir) {
  std::ifstream in(work_dir / "heartbeat", std::ios::binary);
  std::string s;
  std::getline(in, s);
  return s;
}

std::optional<std::int64_t> find_worker(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::int64_t pid = std::stoll(name);
    if (pid != ::getpid() && worker_alive(pid, dir)) return pid;
  }
  return std::nullopt;
}

namespace {

// Starts the worker in a process group of its own with stdin from /dev/null and stdout and
// stderr appended to the given files. posix_spawn (vfork semantics) rather than fork: a fork
// marks every page of the orchestrator copy-on-write, and the page faults that follow are paid
// on every job. Should posix_spawn fail (the worker binary gone
// mid-study, say), fork does the same as before: the reason in the stderr file, exit 127,
// and the attempt fails as crashed rather than stopping the run as a storage error.
pid_t spawn_worker(std::vector<std::string>& args, const std::string& out, const std::string& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = 0;
  const int rc = spawn_in_group(args, fa, pid);
  posix_spawn_file_actions_destroy(&fa);
  if (rc == 0) return pid;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    ::setpgid(0, 0);
    int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (o >= 0) ::dup2(o, 1);
    if (e >= 0) ::dup2(e, 2);
    int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::execv(argv[0], argv.data());
    std::string msg = fmt::format("cannot execute {}: {}\n", args[0], std::strerror(errno));
    (void)!::write(2, msg.data(), msg.size());
    ::_exit(127);
  }
  return pid;
}

// A file descriptor that polls readable when process `pid` ends (Linux 5.3), or -1.
int open_pidfd(std::int64_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, static_cast<pid_t>(pid), 0));
#else
  return -1;
#endif
}

}  // namespace

void LocalExecutor::forget(std::map<std::int64_t, Proc>::iterator it) {
  if (it->second.pidfd >= 0) ::close(it->second.pidfd);
  procs_.erase(it);
}

std::string LocalExecutor::hang_check(Proc& p, double now) {
  if (p.hang_s <= 0 || now < p.next_look) return "";
  p.next_look = now + std::min(1.0, p.hang_s / 4);
  std::string beat = read_heartbeat(p.work_dir);
  if (beat != p.beat) {
    p.beat = beat;
    p.progressed = now;
    return "";
  }
  if (now - p.progressed < p.hang_s) return "";
  return fmt::format("hung: no progress for {:.0f} s (hang_s {:.0f}; last heartbeat: {})",
                     now - p.progressed, p.hang_s, beat.empty() ? "none" : beat);
}

LocalExecutor::LocalExecutor(std::filesystem::path worker, bool spares, const Clock& clock)
    : worker_(std::move(worker)), spares_(spares), clock_(clock) {}

LocalExecutor::~LocalExecutor() {
  for (auto& [id, p] : procs_)
    if (p.pidfd >= 0) ::close(p.pidfd);
}

LaunchInfo LocalExecutor::launch(const LaunchRequest& r) {
  std::filesystem::create_directories(r.work_dir);
  std::string out = (r.work_dir / "worker.out").string();
  std::string err = (r.work_dir / "worker.err").string();
  std::vector<std::string> args = {worker_.string(), "run", r.job_file.string(), "--out",
                                   r.work_dir.string()};
  // The contract's --threads is optional and the worker is single-threaded today (it refuses
  // the option), so it is passed only when more than one thread is asked for.
  if (r.threads > 1) {
    args.push_back("--threads");
    args.push_back(std::to_string(r.threads));
  }
  pid_t pid = -1;
  if (spare_) {
    pid = spare_->hand(std::vector<std::string>(args.begin() + 1, args.end()), out, err);
    if (spare_->refused()) spares_ = false;
    spare_.reset();
  }
  if (pid < 0) {
    pid = spawn_worker(args, out, err);
    ::setpgid(pid, pid);  // for the fork path: no race with the child's own call
  }
  double now = clock_.now();
  procs_[r.attempt_id] =
      Proc{pid, now, r.timeout_s, false, r.work_dir, r.hang_s, "", now, now, open_pidfd(pid)};
  if (spares_) spare_ = SpareWorker::start(worker_);  // loads while this job runs
  return LaunchInfo{host_name(), pid, ""};
}

std::vector<Completion> LocalExecutor::poll_once() {
  std::vector<Completion> done;
  double now = clock_.now();
  for (auto it = procs_.begin(); it != procs_.end();) {
    auto& [id, p] = *it;
    Completion c;
    c.attempt_id = id;
    bool finished = false;
    if (p.timeout_s > 0 && now - p.started > p.timeout_s) {
      ::kill(-static_cast<pid_t>(p.pid), SIGKILL);
      if (!p.adopted) ::waitpid(static_cast<pid_t>(p.pid), nullptr, 0);
      c.timed_out = true;
      c.message =
          fmt::format("killed after {:.0f} s (timeout {:.0f} s)", now - p.started, p.timeout_s);
      finished = true;
    } else if (std::string hung = hang_check(p, now); !hung.empty()) {
      ::kill(-static_cast<pid_t>(p.pid), SIGKILL);
      if (!p.adopted) ::waitpid(static_cast<pid_t>(p.pid), nullptr, 0);
      c.hung = true;
      c.message = hung;
      finished = true;
    } else if (p.adopted) {
      finished = !worker_alive(p.pid, p.work_dir);
      if (finished) c.message = "re-attached process ended; exit status unknown";
    } else {
      int status = 0;
      pid_t rc = ::waitpid(static_cast<pid_t>(p.pid), &status, WNOHANG);
      if (rc == static_cast<pid_t>(p.pid)) {
        finished = true;
        if (WIFEXITED(status)) c.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) {
          c.signal = WTERMSIG(status);
          c.message = fmt::format("killed by signal {} ({})", *c.signal, strsignal(*c.signal));
        }
      } else if (rc < 0 && errno == ECHILD) {
        finished = true;
        c.message = "process vanished";
      }
    }
    if (finished) {
      done.push_back(c);
      auto gone = it++;
      forget(gone);
    } else {
      ++it;
    }
  }
  return done;
}

std::vector<Completion> LocalExecutor::wait(std::chrono::milliseconds timeout) {
  auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    auto done = poll_once();
    const auto now = std::chrono::steady_clock::now();
    if (!done.empty() || procs_.empty() || now >= until) return done;
    // Sleep until a worker ends (its pidfd turns readable) or 20 ms pass, whichever is first:
    // the timeout keeps the hang and time-limit checks going; the pidfds make a finished
    // worker's successor start at once rather than up to 20 ms later, on every job.
    const int ms = static_cast<int>(std::clamp<long long>(
        std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count(), 1, 20));
    std::vector<pollfd> fds;
    for (const auto& [id, p] : procs_)
      if (p.pidfd >= 0) fds.push_back({p.pidfd, POLLIN, 0});
    if (fds.size() == procs_.size())
      (void)::poll(fds.data(), fds.size(), ms);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  }
}

Reattach LocalExecutor::reattach(const AttemptRecord& a) {
  // No host and no pid: the orchestrator died after starting the worker but before recording
  // the launch. The worker's command line names its attempt directory, so it is found all the
  // same rather than run a second time beside itself.
  if (!a.host.empty() && a.host != host_name()) return Reattach::gone;
  if (a.host.empty() && a.pid) return Reattach::gone;
  std::optional<std::int64_t> pid = a.pid ? a.pid : find_worker(a.work_dir);
  if (!pid || !worker_alive(*pid, a.work_dir)) return Reattach::gone;
  double now = clock_.now();
  procs_[a.attempt_id] = Proc{
      *pid, a.started_at, a.timeout_s,     true, a.work_dir, a.hang_s, read_heartbeat(a.work_dir),
      now,  now,          open_pidfd(*pid)};
  return Reattach::adopted;
}

bool LocalExecutor::request_yield(std::int64_t attempt_id) {
  auto it = procs_.find(attempt_id);
  if (it == procs_.end()) return false;
  // The worker itself, not its group: a worker checkpoints on SIGUSR1 and stops (exit 5).
  return ::kill(static_cast<pid_t>(it->second.pid), SIGUSR1) == 0;
}

void LocalExecutor::cancel(std::int64_t attempt_id) {
  auto it = procs_.find(attempt_id);
  if (it == procs_.end()) return;
  auto& p = it->second;
  ::kill(-static_cast<pid_t>(p.pid), SIGTERM);
  for (int i = 0; i < 100; ++i) {
    bool gone = p.adopted ? !worker_alive(p.pid, p.work_dir)
                          : ::waitpid(static_cast<pid_t>(p.pid), nullptr, WNOHANG) != 0;
    if (gone) {
      forget(it);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(-static_cast<pid_t>(p.pid), SIGKILL);
  if (!p.adopted) ::waitpid(static_cast<pid_t>(p.pid), nullptr, 0);
  forget(it);
}

}  // namespace jamlab::orch
