#include <spdlog/spdlog.h>
#include <unistd.h>

#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "exec/dry_run_executor.hpp"
#include "exec/local_executor.hpp"
#include "exec/slurm_commands.hpp"
#include "exec/slurm_executor.hpp"
#include "exec/worker_binary.hpp"
#include "exec/worker_preflight.hpp"
#include "sched/scheduler.hpp"
#include "study/study_parser.hpp"

namespace jamlab::orch {

// Attempts queued on Slurm at once unless --jobs says otherwise.
constexpr int kSlurmDefaultSlots = 1000;

std::filesystem::path find_worker(const std::optional<std::filesystem::path>& given) {
  if (given) return *given;
  if (const char* env = std::getenv("JAMLAB_WORKER")) return env;
  std::error_code ec;
  auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : self.parent_path()) / "jamlab-worker";
}

namespace {

// The worker's checks of every job the study starts with, in a scratch directory that is
// removed afterwards: for commands that promise to record nothing.
std::vector<std::string> preflight_in_scratch(const Study& study,
                                              const std::filesystem::path& worker) {
  char scratch_template[] = "/tmp/jamlab-validate-XXXXXX";
  const char* scratch = ::mkdtemp(scratch_template);
  if (!scratch) return {"cannot make a scratch directory in /tmp"};
  std::vector<std::string> problems;
  try {
    problems = preflight_jobs(study, worker, scratch);
  } catch (const std::exception& e) {
    problems.push_back(e.what());
  }
  std::error_code ec;
  std::filesystem::remove_all(scratch, ec);
  return problems;
}

}  // namespace

int validate_command(const std::filesystem::path& file,
                     const std::optional<std::filesystem::path>& worker_path) {
  Study s;
  try {
    s = load_study(file);
  } catch (const StudyError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadStudy;
  }
  // The same worker checks as `run`, so that a study validate passes is one run accepts.
  const auto worker = find_worker(worker_path);
  if (::access(worker.c_str(), X_OK) != 0) {
    std::cerr << "worker " << worker.string()
              << " is not an executable file (build target jamlab-worker, or pass --worker)\n";
    return kExitError;
  }
  std::vector<std::string> problems = preflight_in_scratch(s, worker);
  if (!problems.empty()) {
    for (const auto& p : problems) std::cerr << file.string() << ": " << p << "\n";
    return kExitBadStudy;
  }
  std::size_t n = 0;
  for (const auto& st : s.stages) n += st.combinations.size();
  std::cout << file.string() << ": ok (study '" << s.name << "', " << s.stages.size() << " stages, "
            << n << " grid points/histories)\n";
  return kExitOk;
}

namespace {

// An executor, or the exit code that says why there is none (the reason is logged).
struct MadeExecutor {
  std::unique_ptr<Executor> exec;
  int rc = kExitOk;
};

MadeExecutor local_executor(const RunArgs& a, const Study& study, std::filesystem::path worker,
                            SchedulerOptions& opt) {
  if (::access(worker.c_str(), X_OK) != 0) {
    spdlog::error(
        "worker {} is not an executable file (build target jamlab-worker, or pass --worker)",
        worker.string());
    return {nullptr, kExitError};
  }
  try {
    const auto bin_dir = a.db.parent_path() / (a.db.stem().string() + "-bin");
    const WorkerBinary staged = stage_worker_binary(worker, std::filesystem::absolute(bin_dir));
    worker = staged.path;
    opt.worker_sha = staged.sha256;
  } catch (const std::exception& e) {
    spdlog::error("cannot keep a copy of the worker beside the database: {}", e.what());
    return {nullptr, kExitError};
  }
  std::vector<std::string> problems;
  try {
    problems = preflight_jobs(study, worker, opt.runs_dir / "preflight");
  } catch (const std::exception& e) {
    spdlog::error("cannot use the runs directory {}: {}", opt.runs_dir.string(), e.what());
    return {nullptr, kExitError};
  }
  if (!problems.empty()) {
    for (const auto& p : problems) spdlog::error("{}: {}", a.study.string(), p);
    return {nullptr, kExitBadStudy};
  }
  return {std::make_unique<LocalExecutor>(worker, /*spares=*/true)};
}

// The study's execution.slurm, overridden by the command line.
MadeExecutor slurm_executor(const RunArgs& a, const Study& study,
                            const std::filesystem::path& worker, const SchedulerOptions& opt) {
  SlurmSettings slurm = study.execution.slurm;
  const auto& o = a.slurm;
  if (o.partition) slurm.partition = *o.partition;
  if (o.time_limit) slurm.time_limit = *o.time_limit;
  if (o.cpus_per_task) slurm.cpus_per_task = *o.cpus_per_task;
  if (o.array_limit) slurm.array_limit = *o.array_limit;
  if (o.signal_lead_s) slurm.signal_lead_s = *o.signal_lead_s;
  for (const auto& arg : o.sbatch_args) slurm.sbatch_args.push_back(arg);
  if (!slurm.time_limit.empty()) {
    try {
      double limit = parse_slurm_time_s(slurm.time_limit);
      if (slurm.signal_lead_s >= limit) {
        spdlog::error(
            "--signal-lead: {} s is not below the time limit {} ({:.0f} s): every attempt "
            "would be told to checkpoint as soon as it starts",
            slurm.signal_lead_s, slurm.time_limit, limit);
        return {nullptr, kExitError};
      }
    } catch (const std::invalid_argument& e) {
      spdlog::error("--time-limit: {}", e.what());
      return {nullptr, kExitError};
    }
  }
  if (::access(worker.c_str(), X_OK) != 0) {
    spdlog::error(
        "worker {} is not an executable file (pass --worker, a path the compute "
        "nodes see)",
        worker.string());
    return {nullptr, kExitError};
  }
  // The same checks as locally, on this host: a bad job fails here, not in the queue.
  auto problems = preflight_jobs(study, worker, opt.runs_dir / "preflight");
  if (!problems.empty()) {
    for (const auto& p : problems) spdlog::error("{}: {}", a.study.string(), p);
    return {nullptr, kExitBadStudy};
  }
  SlurmExecutorOptions so;
  so.slurm = slurm;
  so.worker = std::filesystem::absolute(worker);
  so.script_dir = opt.runs_dir / "slurm";
  so.name_prefix = "jamlab-" + study.name;
  so.threads = study.execution.threads_per_worker;
  if (o.poll_s) so.poll_s = *o.poll_s;
  return {std::make_unique<SlurmExecutor>(so, std::make_unique<ProcessRunner>())};
}

MadeExecutor dry_run_executor(const RunArgs& a, const Study& study,
                              const std::filesystem::path& worker) {
  // A dry run promises what `run` would do, so it refuses what `run` refuses.
  if (::access(worker.c_str(), X_OK) == 0) {
    auto problems = preflight_in_scratch(study, worker);
    if (!problems.empty()) {
      for (const auto& p : problems) spdlog::error("{}: {}", a.study.string(), p);
      return {nullptr, kExitBadStudy};
    }
  }
  return {std::make_unique<DryRunExecutor>(worker, std::cout)};
}

int run_scheduler(Db& db, const Study& study, Executor& exec, const SchedulerOptions& opt) {
  try {
    Scheduler sched(db, study, exec, opt);
    if (!exec.executes()) {
      int n = sched.plan();
      std::cout << "# " << n << " job(s) would start now; bisection and scaling stages add more "
                << "as results arrive. Nothing was recorded.\n";
      return kExitOk;
    }
    spdlog::info("study '{}': {} stage(s), {} worker(s) at once, runs in {}", study.name,
                 study.stages.size(), opt.slots, opt.runs_dir.string());
    RunSummary s = sched.run();
    if (s.interrupted) return kExitInterrupted;
    spdlog::info("study '{}' finished: {} jobs, {} done, {} failed", study.name, s.jobs_total,
                 s.jobs_done, s.jobs_failed);
    return s.jobs_failed > 0 ? kExitIncomplete : kExitOk;
  } catch (const StudyConflict& e) {
    spdlog::error("{}", e.what());
    return kExitRefused;
  } catch (const DatabaseBusy& e) {
    spdlog::error("{}", e.what());
    return kExitRefused;
  } catch (const StorageError& e) {
    spdlog::error("{}", e.what());
    return kExitError;
  } catch (const ExecutorMismatch& e) {
    spdlog::error("{}", e.what());
    return kExitRefused;
  }
}

}  // namespace

int run_command(const RunArgs& a, const std::atomic<int>& interrupt) {
  // The runs directory sits beside the database and would otherwise create a mistyped path.
  const auto db_dir = a.db.parent_path();
  if (!db_dir.empty() && !std::filesystem::is_directory(db_dir)) {
    spdlog::error("--db: {}: the directory {} does not exist", a.db.string(), db_dir.string());
    return kExitError;
  }
  Study study;
  try {
    study = load_study(a.study);
  } catch (const StudyError& e) {
    spdlog::error("{}: {}", a.study.string(), e.what());
    return kExitBadStudy;
  }
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  // On Slurm the cluster decides how many run: everything ready is queued (--array-limit
  // throttles each submission), so --jobs only caps attempts in the queue at once.
  SchedulerOptions opt;
  opt.slots = a.jobs.value_or(
      a.executor == "slurm"
          ? kSlurmDefaultSlots
          : std::max(1, static_cast<int>(cores) / study.execution.threads_per_worker));
  opt.allow_new_version = a.new_version;
  opt.command = a.command_line;
  opt.interrupt = &interrupt;
  opt.runs_dir = a.runs_dir.value_or(a.db.parent_path() / (a.db.stem().string() + "-runs"));
  if (opt.runs_dir.is_relative()) opt.runs_dir = std::filesystem::absolute(opt.runs_dir);
  Progress progress(::isatty(2) && spdlog::get_level() <= spdlog::level::info);
  opt.progress = &progress;
  opt.progress_every_s = a.progress_every_s;
  const auto worker = find_worker(a.worker);
  MadeExecutor made;
  if (a.executor == "local") {
    made = local_executor(a, study, worker, opt);
  } else if (a.executor == "slurm") {
    made = slurm_executor(a, study, worker, opt);
  } else if (a.executor == "dry-run") {
    made = dry_run_executor(a, study, worker);
  } else {
    spdlog::error("--executor: '{}': unknown (local, slurm or dry-run)", a.executor);
    return kExitError;
  }
  if (!made.exec) return made.rc;
  std::unique_ptr<Db> db;
  try {
    db = open_database(a.db, false);
  } catch (const DbError& e) {
    spdlog::error("{}", e.what());
    return kExitRefused;
  }
  return run_scheduler(*db, study, *made.exec, opt);
}

}  // namespace jamlab::orch
