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

// The sbatch request for one batch of `tasks` attempts: an array when there are several.
SbatchRequest batch_request(const SlurmExecutorOptions& opt, const std::string& name, int tasks) {
  const bool array = tasks > 1;
  SbatchRequest s;
  s.job_name = name;
  s.script = opt.script_dir / (name + ".sh");
  s.chdir = opt.script_dir;
  s.output = opt.script_dir / (array ? name + "-%a.out" : name + ".out");
  s.tasks = tasks;
  s.array_limit = opt.slurm.array_limit;
  s.cpus_per_task = opt.slurm.cpus_per_task.value_or(opt.threads);
  s.signal_lead_s = opt.slurm.signal_lead_s;
  s.partition = opt.slurm.partition;
  s.time_limit = opt.slurm.time_limit;
  s.extra = opt.slurm.sbatch_args;
  return s;
}

// The manifest, the batch script and each attempt's submission file, all before sbatch runs.
void write_batch_files(const SlurmExecutorOptions& opt, const SbatchRequest& s,
                       const std::vector<LaunchRequest>& batch,
                       const std::vector<std::string>& argv) {
  const bool array = batch.size() > 1;
  std::vector<ManifestLine> lines;
  for (const auto& r : batch) lines.push_back({r.work_dir, r.job_file});
  auto manifest = opt.script_dir / (s.job_name + ".tsv");
  try {
    contract::write_file_atomically(manifest, manifest_text(lines));
    contract::write_file_atomically(
        s.script, batch_script_text(opt.worker, manifest, s.cpus_per_task, shell_quote(argv)));
    std::filesystem::permissions(s.script, std::filesystem::perms::owner_exec,
                                 std::filesystem::perm_options::add);
    for (std::size_t i = 0; i < batch.size(); ++i)
      contract::write_file_atomically(
          batch[i].work_dir / kSubmissionFile,
          fmt::format("{} {}\n", s.job_name, array ? std::to_string(i) : "-"));
  } catch (const std::exception& e) {
    throw SlurmSubmitError(
        fmt::format("cannot write the batch script {}: {}", s.script.string(), e.what()));
  }
}

// The job id from one sbatch call, or empty with `failure` saying why there is none.
std::string sbatch_job_id(const CommandResult& r, std::string& failure) {
  if (r.exit_code != 0) {
    failure = fmt::format("sbatch failed (exit {}): {}", r.exit_code, first_line(r.err + r.out));
    return "";
  }
  try {
    return parse_sbatch_output(r.out);
  } catch (const std::invalid_argument& e) {
    failure = e.what();
    return "";
  }
}

// Whether record r is the one of the task (job_id, index): an array task is listed among the
// tasks of its array job's record, a job submitted alone has a record with no tasks.
bool same_task(const SlurmJobRecord& r, const std::string& job_id,
               const std::optional<int>& index) {
  if (!index) return r.job_id == job_id && r.tasks.empty();
  return r.job_id == job_id && std::find(r.tasks.begin(), r.tasks.end(), *index) != r.tasks.end();
}

// The record of one task among those the queries returned, null when none names it. A record
// by the task's own raw id serves until one by (job id, index) turns up.
const SlurmJobRecord* record_of(const std::vector<SlurmJobRecord>& recs, const std::string& job_id,
                                const std::optional<int>& index, const std::string& raw_job_id) {
  const SlurmJobRecord* found = nullptr;
  for (const auto& r : recs) {
    bool same = same_task(r, job_id, index);
    // sacct -c names array tasks by their own id.
    if (same || (!raw_job_id.empty() && r.raw_job_id == raw_job_id && r.tasks.empty())) {
      found = &r;
      if (same) break;
    }
  }
  return found;
}

// The completion of a task whose record Slurm shows in a terminal state.
void describe_terminal(const SlurmJobRecord& found, const std::string& ext, Completion& c) {
  c.batch_state = found.state;
  c.exit_code = found.exit_code;
  c.signal = found.signal;
  c.message = fmt::format("Slurm job {} {}", ext, found.state);
  if (found.exit_code) c.message += fmt::format(", exit code {}", *found.exit_code);
  if (found.signal) c.message += fmt::format(", signal {}", *found.signal);
  if (!found.reason.empty() && found.reason != "None")
    c.message += fmt::format(" ({})", found.reason);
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
  if (queued_.empty()) return {};
  std::vector<LaunchRequest> batch;
  batch.swap(queued_);
  std::filesystem::create_directories(opt_.script_dir);
  // Unique across orchestrator restarts: the name is how a lost submission is found again.
  std::string tag =
      fmt::format("{}-{}-{}", static_cast<long long>(now_seconds() * 1000), ::getpid(), ++batches_);
  std::string name = opt_.name_prefix + "-" + tag;
  bool array = batch.size() > 1;
  SbatchRequest s = batch_request(opt_, name, static_cast<int>(batch.size()));
  auto argv = sbatch_argv(s);
  write_batch_files(opt_, s, batch, argv);
  std::string job_id = submit(argv, name);
  spdlog::info("submitted {} attempt(s) as Slurm job {}{}", batch.size(), job_id,
               array && s.array_limit > 0 ? fmt::format(" (array, {} at once)", s.array_limit)
               : array                    ? " (array)"
                                          : "");
  return track(batch, job_id);
}

std::string SlurmExecutor::submit(const std::vector<std::string>& argv, const std::string& name) {
  // A refused sbatch is the cluster's problem (a wrong partition, slurmctld down), not the
  // jobs': failing them would use up their attempts. A few tries, then the orchestrator stops;
  // the attempts it leaves are found unsubmitted on restart and re-queued without counting.
  for (int attempt = 1;; ++attempt) {
    submissions.push_back(argv);
    std::string failure;
    std::string job_id = sbatch_job_id(runner_->run(argv), failure);
    if (!job_id.empty()) return job_id;
    // sbatch may have timed out after slurmctld took the job: the unique name tells.
    if (auto found = job_named(name)) return *found;
    if (attempt >= opt_.submit_tries)
      throw SlurmSubmitError(fmt::format("{} ({} tries; {})", failure, attempt, shell_quote(argv)));
    spdlog::warn("{}; trying again in {:.0f} s", failure, opt_.submit_retry_s * attempt);
    std::this_thread::sleep_for(std::chrono::duration<double>(opt_.submit_retry_s * attempt));
  }
}

std::vector<std::pair<std::int64_t, LaunchInfo>> SlurmExecutor::track(
    const std::vector<LaunchRequest>& batch, const std::string& job_id) {
  std::vector<std::pair<std::int64_t, LaunchInfo>> out;
  const bool array = batch.size() > 1;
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

std::vector<SlurmJobRecord> SlurmExecutor::query_tasks() {
  std::set<std::string> ids;
  std::vector<std::string> raw;
  for (const auto& [id, t] : tasks_) {
    ids.insert(t.job_id);
    if (!t.raw_job_id.empty() && t.raw_job_id != t.job_id) raw.push_back(t.raw_job_id);
  }
  return query({ids.begin(), ids.end()}, raw);
}

bool SlurmExecutor::settled(Task& t, const SlurmJobRecord* found, double now, Completion& c) {
  std::string ext = slurm_external_id(t.job_id, t.index);
  if (found) {
    t.unknown_since = 0;
    // A pending array remainder lists many tasks under the array job's id: not this task's id.
    if (found->tasks.size() <= 1) t.raw_job_id = found->raw_job_id;
    if (slurm_phase(found->state) != SlurmPhase::terminal) return false;
    describe_terminal(*found, ext, c);
    return true;
  }
  // Nobody knows the job: only its result file can say it is done.
  auto result = contract::read_worker_result(t.work_dir / "result.json");
  if (t.unknown_since == 0) t.unknown_since = now;
  if (std::holds_alternative<contract::WorkerResult>(result)) {
    c.batch_state = "unknown";
    c.message = fmt::format("Slurm no longer knows job {}; its result file settles it", ext);
    return true;
  }
  if (now - t.unknown_since > opt_.unknown_timeout_s) {
    c.batch_state = "unknown";
    c.message = fmt::format(
        "Slurm no longer knows job {} (not in scontrol, sacct or the job completion log) and "
        "it left no result for {:.0f} s",
        ext, now - t.unknown_since);
    return true;
  }
  return false;
}

std::vector<Completion> SlurmExecutor::poll() {
  std::vector<Completion> done;
  auto recs = query_tasks();
  double now = now_seconds();
  for (auto it = tasks_.begin(); it != tasks_.end();) {
    auto& [attempt_id, t] = *it;
    Completion c;
    c.attempt_id = attempt_id;
    if (settled(t, record_of(recs, t.job_id, t.index, t.raw_job_id), now, c)) {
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
