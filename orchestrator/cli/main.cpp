// jamlab: the study orchestrator (run, status, report, export, validate).
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>

#include "cli/commands.hpp"
#include "db/db_error.hpp"
#include "jamlab/version.hpp"

namespace {

std::atomic<int> g_interrupt{0};

extern "C" void on_signal(int) {
  // The first signal asks the workers to checkpoint, the second stops them (the scheduler
  // reads the count); a third, if the loop itself is stuck, leaves at once.
  if (g_interrupt.fetch_add(1) >= 2) std::_Exit(jamlab::orch::kExitInterrupted);
}

using namespace jamlab::orch;

// Everything the command line sets; the subcommands' options write here.
struct Options {
  std::string level = "info", log_file;
  RunArgs run;
  int jobs = 0;
  std::string worker, runs_dir;
  std::string db, table, html_out, format = "csv", out_file, report_study;
  std::string job_state, job_key, study_file;
  std::int64_t history_id = 0;
  std::vector<std::string> job_keys;
  bool dry_run_clean = false;
};

struct Commands {
  CLI::App *run = nullptr, *status = nullptr, *report = nullptr, *exp = nullptr, *jobs = nullptr,
           *show = nullptr, *retry = nullptr, *clean = nullptr, *validate = nullptr;
};

void add_run(CLI::App& app, Options& o, Commands& k) {
  k.run = app.add_subcommand("run", "run (or continue) a study");
  k.run->add_option("study", o.run.study, "study JSON file")->required()->check(CLI::ExistingFile);
  k.run->add_option("--db", o.run.db, "SQLite database file (created if missing)")->required();
  k.run->add_option("--jobs,-j", o.jobs, "workers at once (default: cores / threads per worker)")
      ->check(CLI::Validator(
          [](std::string& v) {
            int k = 0;
            return CLI::detail::lexical_cast(v, k) && k >= 1
                       ? std::string()
                       : "'" + v + "': the number of workers at once must be 1 or more";
          },
          "INT>=1"));
  k.run->add_option("--executor", o.run.executor, "local, slurm or dry-run")
      ->check(CLI::IsMember({"local", "slurm", "dry-run"}));
  // Slurm: each overrides the study's execution.slurm (docs/slurm.md).
  k.run->add_option("--partition", o.run.slurm.partition, "Slurm partition (sbatch --partition)");
  k.run->add_option("--time-limit", o.run.slurm.time_limit,
                    "Slurm time limit per attempt (sbatch --time, e.g. 2:00:00)");
  k.run
      ->add_option("--cpus-per-task", o.run.slurm.cpus_per_task,
                   "CPUs per Slurm task = worker threads (default: threads_per_worker)")
      ->check(CLI::PositiveNumber);
  k.run
      ->add_option("--sbatch-arg", o.run.slurm.sbatch_args,
                   "extra sbatch argument, e.g. --sbatch-arg=--account=phys (repeatable)")
      ->allow_extra_args(false);
  k.run
      ->add_option("--array-limit", o.run.slurm.array_limit,
                   "array tasks of one submission running at once (%K; 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  k.run
      ->add_option("--signal-lead", o.run.slurm.signal_lead_s,
                   "seconds before the time limit the worker is told to checkpoint (USR1)")
      ->check(CLI::Range(1, 65535));
  k.run->add_option("--slurm-poll", o.run.slurm.poll_s, "seconds between Slurm queries")
      ->check(CLI::PositiveNumber);
  k.run->add_option("--worker", o.worker, "path of jamlab-worker (default: beside jamlab)");
  k.run->add_option("--runs-dir", o.runs_dir, "attempt directories (default: DB-stem-runs/)");
  k.run
      ->add_option("--progress-every", o.run.progress_every_s,
                   "seconds between progress lines when stderr is not a terminal (0: none)")
      ->check(CLI::NonNegativeNumber);
  k.run->add_flag("--new-version", o.run.new_version,
                  "accept a changed study as a new version instead of refusing it");
}

void add_database_commands(CLI::App& app, Options& o, Commands& k) {
  k.status = app.add_subcommand("status", "jobs per state, bisection brackets, ETA");
  k.status->add_option("--db", o.db, "database")->required();
  k.report = app.add_subcommand("report", "Table I-style results beside the paper's");
  k.report->add_option("--db", o.db, "database")->required();
  k.report->add_option("--html", o.html_out,
                       "write one self-contained HTML report (figures inline) to this file");
  k.report->add_option("--study", o.report_study,
                       "only this study (default: every study in the database)");
  k.exp = app.add_subcommand("export", "a table or view as CSV or JSON");
  k.exp->add_option("--db", o.db, "database")->required();
  k.exp->add_option("--table", o.table, "table or view name")->required();
  k.exp->add_option("--format", o.format, "csv (default) or json")
      ->check(CLI::IsMember({"csv", "json"}));
  k.exp->add_flag_callback(
      "--csv", [&] { o.format = "csv"; }, "same as --format csv");
  k.exp->add_option("--out", o.out_file, "write to this file instead of stdout");
  k.jobs = app.add_subcommand("jobs", "list jobs: id, hash, state, history, result");
  k.jobs->add_option("--db", o.db, "database")->required();
  k.jobs->add_option("--state", o.job_state, "pending, running, done or failed")
      ->check(CLI::IsMember({"pending", "running", "done", "failed"}));
  k.jobs->add_option("--history", o.history_id, "only jobs of this history id");
  k.show = app.add_subcommand("show", "one job: directory, job.json, result, attempts");
  k.show->add_option("--db", o.db, "database")->required();
  k.show->add_option("job", o.job_key, "job id or hash prefix")->required();
  k.retry = app.add_subcommand("retry", "queue failed jobs again (all, or those named)");
  k.retry->add_option("--db", o.db, "database")->required();
  k.retry->add_option("jobs", o.job_keys, "job ids or hash prefixes (default: every failed job)");
  k.clean =
      app.add_subcommand("clean", "delete run files no result needs (results and packings stay)");
  k.clean->add_option("--db", o.db, "database")->required();
  k.clean->add_flag("--dry-run", o.dry_run_clean, "only say what would be deleted");
  k.validate = app.add_subcommand("validate",
                                  "check a study file and every job it starts with, as run does");
  k.validate->add_option("study", o.study_file, "study JSON file")->required();
  k.validate->add_option("--worker", o.worker, "path of jamlab-worker (default: beside jamlab)");
}

// stderr, and --log-file when given; false (after saying why) when the file cannot be opened.
bool set_up_logging(const Options& o) {
  std::vector<spdlog::sink_ptr> sinks = {std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!o.log_file.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(o.log_file));
    } catch (const spdlog::spdlog_ex& e) {
      std::cerr << "--log-file: " << o.log_file << ": " << e.what() << "\n";
      return false;
    }
  }
  auto logger = std::make_shared<spdlog::logger>("jamlab", sinks.begin(), sinks.end());
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(o.level));
  spdlog::set_pattern("%H:%M:%S %^%l%$ %v");
  return true;
}

int dispatch(Options& o, const Commands& k, int argc, char** argv) {
  if (*k.run) {
    if (o.jobs > 0) o.run.jobs = o.jobs;
    if (!o.worker.empty()) o.run.worker = o.worker;
    if (!o.runs_dir.empty()) o.run.runs_dir = o.runs_dir;
    for (int i = 0; i < argc; ++i) o.run.command_line += (i ? " " : "") + std::string(argv[i]);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_signal);
    return run_command(o.run, g_interrupt);
  }
  if (*k.status) return status_command(o.db);
  if (*k.report)
    return o.html_out.empty() ? report_command(o.db, o.report_study)
                              : html_report_command(o.db, o.html_out, o.report_study);
  if (*k.exp) return export_command(o.db, o.table, o.format, o.out_file);
  if (*k.jobs)
    return jobs_command(
        o.db, o.job_state.empty() ? std::nullopt : std::optional<std::string>(o.job_state),
        k.jobs->count("--history") ? std::optional<std::int64_t>(o.history_id) : std::nullopt);
  if (*k.show) return show_command(o.db, o.job_key);
  if (*k.retry) return retry_command(o.db, o.job_keys);
  if (*k.clean) return clean_command(o.db, o.dry_run_clean);
  if (*k.validate)
    return validate_command(o.study_file, o.worker.empty()
                                              ? std::nullopt
                                              : std::optional<std::filesystem::path>(o.worker));
  return kExitError;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace jamlab::orch;
  CLI::App app{"jamlab: event-driven study orchestrator for jamming simulations"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("jamlab ") + jamlab::kVersion + " (" +
                                        jamlab::kGitCommit + ", " + jamlab::kBuildType + ")");
  // Global options may follow the subcommand too (`jamlab run --log-level debug ...`).
  app.fallthrough();
  Options o;
  app.add_option("--log-level", o.level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--log-file", o.log_file, "also append the log to this file");
  Commands k;
  add_run(app, o, k);
  add_database_commands(app, o, k);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and --version exit 0; every mistake on the command line exits 2, as a bad study.
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadStudy;
  }
  if (!set_up_logging(o)) return kExitBadStudy;
  try {
    return dispatch(o, k, argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitError;
  }
}
