#include "exec/slurm_executor.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "contract/atomic_file.hpp"
#include "contract/worker_result.hpp"
#include "exec/batch_script.hpp"
#include "exec/slurm_state.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

// Written into each attempt's directory before sbatch runs: if the orchestrator dies before it
// records the job id, the next one finds the job by this name instead of submitting it again.
constexpr const char* kSubmissionFile = "slurm-submission";

std::string first_line(const std::string& s) {
  std::string l = s.substr(0, s.find('\n'));
  return l.empty() ? s : l;
}

}  // namespace

SlurmExecutor::SlurmExecutor(SlurmExecutorOptions options, std::unique_ptr<CommandRunner> runner)
    : opt_(std::move(options)), runner_(std::move(runner)) {}

LaunchInfo SlurmExecutor::launch(const LaunchRequest& request) {
  queued_.push_back(request);
  LaunchInfo deferred;
  deferred.deferred = true;
  return deferred;
}

std::vector<std::pair<std::int64_t, LaunchInfo>> SlurmExecutor::flush() {
  std::vector<std::pair<std::int64_t, LaunchInfo>> out;
  if (queued_.empty()) return out;
  std::vector<LaunchRequest> batch;
  batch.swap(queued_);
  std::filesystem::create_directories(opt_.script_dir);
  // Unique across orchestrator restarts: the name is how a lost submission is found again.
  std::string tag =
      fmt::format("{}-{}-{}", static_cast<long long>(now_seconds() * 1000), ::getpid(), ++batches_);
  std::string name = opt_.name_prefix + "-" + tag;
  bool array = batch.size() > 1;
  std::vector<ManifestLine> lines;
  for (const auto& r : batch) lines.push_back({r.work_dir, r.job_file});
  auto manifest = opt_.script_dir / (name + ".tsv");
  auto script = opt_.script_dir / (name + ".sh");
  SbatchRequest s;
  s.job_name = name;
  s.script = script;
  s.chdir = opt_.script_dir;
  s.output = opt_.script_dir / (array ? name + "-%a.out" : name + ".out");
  s.tasks = static_cast<int>(batch.size());
  s.array_limit = opt_.slurm.array_limit;
  s.cpus_per_task = opt_.slurm.cpus_per_task.value_or(opt_.threads);
  s.signal_lead_s = opt_.slurm.signal_lead_s;
  s.partition = opt_.slurm.partition;
  s.time_limit = opt_.slurm.time_limit;
  s.extra = opt_.slurm.sbatch_args;
  auto argv = sbatch_argv(s);
  try {
    contract::write_file_atomically(manifest, manifest_text(lines));
    contract::write_file_atomically(
        script, batch_script_text(opt_.worker, manifest, s.cpus_per_task, shell_quote(argv)));
    std::filesystem::permissions(script, std::filesystem::perms::owner_exec,
                                 std::filesystem::perm_options::add);
    for (std::size_t i = 0; i < batch.size(); ++i)
      contract::write_file_atomically(
          batch[i].work_dir / kSubmissionFile,
          fmt::format("{} {}\n", name, array ? std::to_string(i) : "-"));
  } catch (const std::exception& e) {
    throw SlurmSubmitError(
        fmt::format("cannot write the batch script {}: {}", script.string(), e.what()));
  }
  // A refused sbatch is the cluster's problem (a wrong partition, slurmctld down), not the
  // jobs': failing them would use up their attempts. A few tries, then the orchestrator stops;
  // the attempts it leaves are found unsubmitted on restart and re-queued without counting.
  std::string job_id;
  for (int attempt = 1; job_id.empty(); ++attempt) {
    submissions.push_back(argv);
    CommandResult r = runner_->run(argv);
    std::string failure;
    if (r.exit_code != 0) {
      failure = fmt::format("sbatch failed (exit {}): {}", r.exit_code, first_line(r.err + r.out));
    } else {
      try {
        job_id = parse_sbatch_output(r.out);
      } catch (const std::invalid_argument& e) {
        failure = e.what();
      }
    }
    if (!job_id.empty()) break;
    // sbatch may have timed out after slurmctld took the job: the unique name tells.
    if (auto found = job_named(name)) {
      job_id = *found;
      break;
    }
    if (attempt >= opt_.submit_tries)
      throw SlurmSubmitError(fmt::format("{} ({} tries; {})", failure, attempt, shell_quote(argv)));
    spdlog::warn("{}; trying again in {:.0f} s", failure, opt_.submit_retry_s * attempt);
    std::this_thread::sleep_for(std::chrono::duration<double>(opt_.submit_retry_s * attempt));
  }
  spdlog::info("submitted {} attempt(s) as Slurm job {}{}", batch.size(), job_id,
               array && s.array_limit > 0 ? fmt::format(" (array, {} at once)", s.array_limit)
               : array                    ? " (array)"
                                          : "");
  for (std::size_t i = 0; i < batch.size(); ++i) {
    std::optional<int> index = array ? std::optional<int>(static_cast<int>(i)) : std::nullopt;
    tasks_[batch[i].attempt_id] = Task{batch[i].work_dir, job_id, index, "", 0};
    LaunchInfo info;
    info.host = host_name();
    info.external_id = slurm_external_id(job_id, index);
    info.array_index = index;
    out.emplace_back(batch[i].attempt_id, info);
  }
  return out;
}

std::vector<SlurmJobRecord> SlurmExecutor::query(const std::vector<std::string>& job_ids,
                                                 const std::vector<std::string>& raw_ids) {
  std::vector<SlurmJobRecord> all;
  std::set<std::string> missing;
  for (const auto& id : job_ids) {
    CommandResult r = runner_->run({"scontrol", "show", "job", "-o", id});
    // "Invalid job id specified": gone from slurmctld's memory (older than MinJobAge).
    auto recs = r.exit_code == 0 ? parse_scontrol_jobs(r.out) : std::vector<SlurmJobRecord>{};
    if (recs.empty()) missing.insert(id);
    all.insert(all.end(), recs.begin(), recs.end());
  }
  if (missing.empty()) return all;
  std::string list;
  for (const auto& id : missing) list += (list.empty() ? "" : ",") + id;
  CommandResult r =
      runner_->run({"sacct", "-n", "-P", "-X", "-o", "JobID,State,ExitCode", "-j", list});
  if (r.exit_code == 0) {
    auto recs = parse_sacct(r.out);
    all.insert(all.end(), recs.begin(), recs.end());
    return all;
  }
  // No slurmdbd: the job completion log (JobCompType=jobcomp/filetxt) knows ended jobs by
  // their own JobId, which for an array task is the raw id scontrol showed earlier.
  std::string raw;
  for (const auto& id : missing) raw += (raw.empty() ? "" : ",") + id;
  for (const auto& id : raw_ids) raw += "," + id;
  r = runner_->run({"sacct", "-c", "-n", "-P", "-o", "JobID,State,ExitCode", "-j", raw});
  if (r.exit_code == 0) {
    auto recs = parse_sacct(r.out);
    all.insert(all.end(), recs.begin(), recs.end());
  }
  return all;
}

std::vector<Completion> SlurmExecutor::poll() {
  std::vector<Completion> done;
  std::set<std::string> ids;
  std::vector<std::string> raw;
  for (const auto& [id, t] : tasks_) {
    ids.insert(t.job_id);
    if (!t.raw_job_id.empty() && t.raw_job_id != t.job_id) raw.push_back(t.raw_job_id);
  }
  auto recs = query({ids.begin(), ids.end()}, raw);
  double now = now_seconds();
  for (auto it = tasks_.begin(); it != tasks_.end();) {
    auto& [attempt_id, t] = *it;
    const SlurmJobRecord* found = nullptr;
    for (const auto& r : recs) {
      bool same_task = t.index ? (r.job_id == t.job_id && std::find(r.tasks.begin(), r.tasks.end(),
                                                                    *t.index) != r.tasks.end())
                               : (r.job_id == t.job_id && r.tasks.empty());
      // sacct -c names array tasks by their own id.
      if (same_task || (!t.raw_job_id.empty() && r.raw_job_id == t.raw_job_id && r.tasks.empty())) {
        found = &r;
        if (same_task) break;
      }
    }
    std::string ext = slurm_external_id(t.job_id, t.index);
    Completion c;
    c.attempt_id = attempt_id;
    bool finished = false;
    if (found) {
      t.unknown_since = 0;
      // A pending array remainder lists many tasks under the array job's id: not this task's id.
      if (found->tasks.size() <= 1) t.raw_job_id = found->raw_job_id;
      if (slurm_phase(found->state) == SlurmPhase::terminal) {
        finished = true;
        c.batch_state = found->state;
        c.exit_code = found->exit_code;
        c.signal = found->signal;
        c.message = fmt::format("Slurm job {} {}", ext, found->state);
        if (found->exit_code) c.message += fmt::format(", exit code {}", *found->exit_code);
        if (found->signal) c.message += fmt::format(", signal {}", *found->signal);
        if (!found->reason.empty() && found->reason != "None")
          c.message += fmt::format(" ({})", found->reason);
      }
    } else {
      // Nobody knows the job: only its result file can say it is done.
      auto result = contract::read_worker_result(t.work_dir / "result.json");
      if (t.unknown_since == 0) t.unknown_since = now;
      if (std::holds_alternative<contract::WorkerResult>(result)) {
        finished = true;
        c.batch_state = "unknown";
        c.message = fmt::format("Slurm no longer knows job {}; its result file settles it", ext);
      } else if (now - t.unknown_since > opt_.unknown_timeout_s) {
        finished = true;
        c.batch_state = "unknown";
        c.message = fmt::format(
            "Slurm no longer knows job {} (not in scontrol, sacct or the job completion log) and "
            "it left no result for {:.0f} s",
            ext, now - t.unknown_since);
      }
    }
    if (finished) {
      done.push_back(c);
      it = tasks_.erase(it);
    } else {
      ++it;
    }
  }
  return done;
}

std::vector<Completion> SlurmExecutor::wait(std::chrono::milliseconds timeout) {
  auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (tasks_.empty()) return {};
    double now = now_seconds();
    if (now - last_poll_ >= opt_.poll_s) {
      last_poll_ = now;
      auto done = poll();
      if (!done.empty()) return done;
    }
    auto next = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(last_poll_ + opt_.poll_s - now_seconds()));
    if (next >= until) {
      std::this_thread::sleep_until(until);
      return {};
    }
    std::this_thread::sleep_until(next);
  }
}

Reattach SlurmExecutor::reattach(const AttemptRecord& a) {
  if (a.executor != name()) return Reattach::gone;
  if (!a.external_id.empty()) {
    try {
      auto [job, index] = parse_external_id(a.external_id);
      // Adopted even when Slurm has forgotten it: wait() then decides by its result file.
      tasks_[a.attempt_id] = Task{a.work_dir, job, index, "", 0};
      return Reattach::adopted;
    } catch (const std::invalid_argument& e) {
      spdlog::warn("attempt {}: {}", a.attempt_id, e.what());
      return Reattach::gone;
    }
  }
  // Submitted, maybe, but never recorded: look the job up by the name written beforehand.
  std::ifstream in(a.work_dir / kSubmissionFile);
  std::string job_name, index_text;
  if (!(in >> job_name >> index_text)) return Reattach::gone;
  auto found = job_named(job_name);
  if (!found) return Reattach::gone;
  std::string job_id = *found;
  std::optional<int> index;
  if (index_text != "-") index = std::stoi(index_text);
  tasks_[a.attempt_id] = Task{a.work_dir, job_id, index, "", 0};
  LaunchInfo info;
  info.host = a.host.empty() ? host_name() : a.host;
  info.external_id = slurm_external_id(job_id, index);
  info.array_index = index;
  found_[a.attempt_id] = info;
  return Reattach::adopted;
}

std::optional<std::string> SlurmExecutor::job_named(const std::string& job_name) {
  // %F: the array job id (the job id for a job submitted alone).
  CommandResult r = runner_->run({"squeue", "-h", "-t", "all", "--name=" + job_name, "-o", "%F"});
  std::string job_id = first_line(r.out);
  while (!job_id.empty() && std::isspace(static_cast<unsigned char>(job_id.back())))
    job_id.pop_back();
  if (r.exit_code != 0 || job_id.empty() ||
      job_id.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return job_id;
}

std::optional<LaunchInfo> SlurmExecutor::found_launch(std::int64_t attempt_id) const {
  auto it = found_.find(attempt_id);
  if (it == found_.end()) return std::nullopt;
  return it->second;
}

void SlurmExecutor::cancel(std::int64_t attempt_id) {
  std::erase_if(queued_, [&](const LaunchRequest& r) { return r.attempt_id == attempt_id; });
  auto it = tasks_.find(attempt_id);
  if (it == tasks_.end()) return;
  std::string ext = slurm_external_id(it->second.job_id, it->second.index);
  CommandResult r = runner_->run({"scancel", ext});
  if (r.exit_code != 0) spdlog::warn("scancel {} failed: {}", ext, first_line(r.err));
  tasks_.erase(it);
}

}  // namespace jamlab::orch
