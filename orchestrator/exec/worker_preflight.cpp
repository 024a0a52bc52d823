#include "exec/worker_preflight.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "contract/atomic_file.hpp"
#include "study/job_builder.hpp"
#include "util/canonical_json.hpp"

extern char** environ;

namespace jamlab::orch {
namespace {

// Runs `worker validate file`; returns its exit code and what it printed on stderr.
std::pair<int, std::string> validate(const std::filesystem::path& worker,
                                     const std::filesystem::path& file,
                                     const std::filesystem::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string w = worker.string(), f = file.string();
  std::vector<char*> argv = {w.data(), const_cast<char*>("validate"), f.data(), nullptr};
  pid_t pid = 0;
  int rc = posix_spawn(&pid, w.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return {127, fmt::format("cannot run {}", w)};
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string msg = ss.str();
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, msg};
}

}  // namespace

std::vector<std::string> preflight_jobs(const Study& study, const std::filesystem::path& worker,
                                        const std::filesystem::path& scratch, int limit) {
  std::vector<std::string> problems;
  std::filesystem::create_directories(scratch);
  int checked = 0;
  for (const auto& stage : study.stages) {
    if (stage.kind == "scaling") continue;  // its jobs are bisection jobs at other phis
    for (std::size_t i = 0; i < stage.combinations.size() && checked < limit; ++i, ++checked) {
      HistorySpec h = make_history(study, stage.combinations[i]);
      // A bisection's jobs lie between lo and hi; both ends are checked (phi above 0.74).
      std::vector<std::optional<double>> phis = {h.phi};
      if (stage.kind == "bisection") phis = {stage.bisection.lo, stage.bisection.hi};
      for (const auto& phi : phis) {
        auto job = phi ? job_at_phi(probe_history(stage, h.spec), *phi) : h.spec;
        auto file = scratch / fmt::format("preflight-{}.json", checked);
        contract::write_file_atomically(file, job.dump(2));
        auto [rc, msg] = validate(worker, file, scratch / "preflight.err");
        std::filesystem::remove(file);
        if (rc == 0) continue;
        problems.push_back(
            fmt::format("stages[{}] ({}), combination {} {}: rejected by the worker: {}",
                        stage.index, stage.name, i, stage.combinations[i].dump(), msg));
        break;  // one message per combination
      }
    }
  }
  std::error_code ec;
  std::filesystem::remove(scratch / "preflight.err", ec);
  // Leave no empty directories behind a study that never ran.
  std::filesystem::remove(scratch, ec);
  std::filesystem::remove(scratch.parent_path(), ec);
  return problems;
}

}  // namespace jamlab::orch
