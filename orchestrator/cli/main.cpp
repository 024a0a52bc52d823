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

}  // namespace

int main(int argc, char** argv) {
  using namespace jamlab::orch;
  CLI::App app{"jamlab: event-driven study orchestrator for jamming simulations"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("jamlab ") + jamlab::kVersion + " (" +
                                        jamlab::kGitCommit + ", " + jamlab::kBuildType + ")");
  // Global options may follow the subcommand too (`jamlab run --log-level debug ...`).
  app.fallthrough();
  std::string level = "info";
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  std::string log_file;
  app.add_option("--log-file", log_file, "also append the log to this file");

  RunArgs run;
  int jobs = 0;
  std::string worker, runs_dir;
  auto* run_cmd = app.add_subcommand("run", "run (or continue) a study");
  run_cmd->add_option("study", run.study, "study JSON file")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--db", run.db, "SQLite database file (created if missing)")->required();
  run_cmd->add_option("--jobs,-j", jobs, "workers at once (default: cores / threads per worker)")
      ->check(CLI::Validator(
          [](std::string& v) {
            int k = 0;
            return CLI::detail::lexical_cast(v, k) && k >= 1
                       ? std::string()
                       : "'" + v + "': the number of workers at once must be 1 or more";
          },
          "INT>=1"));
  run_cmd->add_option("--executor", run.executor, "local, slurm or dry-run")
      ->check(CLI::IsMember({"local", "slurm", "dry-run"}));
  // Slurm: each overrides the study's execution.slurm (docs/slurm.md).
  run_cmd->add_option("--partition", run.slurm.partition, "Slurm partition (sbatch --partition)");
  run_cmd->add_option("--time-limit", run.slurm.time_limit,
                      "Slurm time limit per attempt (sbatch --time, e.g. 2:00:00)");
  run_cmd
      ->add_option("--cpus-per-task", run.slurm.cpus_per_task,
                   "CPUs per Slurm task = worker threads (default: threads_per_worker)")
      ->check(CLI::PositiveNumber);
  run_cmd
      ->add_option("--sbatch-arg", run.slurm.sbatch_args,
                   "extra sbatch argument, e.g. --sbatch-arg=--account=phys (repeatable)")
      ->allow_extra_args(false);
  run_cmd
      ->add_option("--array-limit", run.slurm.array_limit,
                   "array tasks of one submission running at once (%K; 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  run_cmd
      ->add_option("--signal-lead", run.slurm.signal_lead_s,
                   "seconds before the time limit the worker is told to checkpoint (USR1)")
      ->check(CLI::Range(1, 65535));
  run_cmd->add_option("--slurm-poll", run.slurm.poll_s, "seconds between Slurm queries")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--worker", worker, "path of jamlab-worker (default: beside jamlab)");
  run_cmd->add_option("--runs-dir", runs_dir, "attempt directories (default: DB-stem-runs/)");
  run_cmd
      ->add_option("--progress-every", run.progress_every_s,
                   "seconds between progress lines when stderr is not a terminal (0: none)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--new-version", run.new_version,
                    "accept a changed study as a new version instead of refusing it");

  std::string db, table;
  auto* status_cmd = app.add_subcommand("status", "jobs per state, bisection brackets, ETA");
  status_cmd->add_option("--db", db, "database")->required();
  auto* report_cmd = app.add_subcommand("report", "Table I-style results beside the paper's");
  report_cmd->add_option("--db", db, "database")->required();
  std::string html_out;
  report_cmd->add_option("--html", html_out,
                         "write one self-contained HTML report (figures inline) to this file");
  auto* export_cmd = app.add_subcommand("export", "a table or view as CSV or JSON");
  export_cmd->add_option("--db", db, "database")->required();
  export_cmd->add_option("--table", table, "table or view name")->required();
  std::string format = "csv";
  std::string out_file;
  export_cmd->add_option("--format", format, "csv (default) or json")
      ->check(CLI::IsMember({"csv", "json"}));
  export_cmd->add_flag_callback(
      "--csv", [&] { format = "csv"; }, "same as --format csv");
  export_cmd->add_option("--out", out_file, "write to this file instead of stdout");
  std::string job_state, job_key;
  std::int64_t history_id = 0;
  std::vector<std::string> job_keys;
  bool dry_run_clean = false;
  auto* jobs_cmd = app.add_subcommand("jobs", "list jobs: id, hash, state, history, result");
  jobs_cmd->add_option("--db", db, "database")->required();
  jobs_cmd->add_option("--state", job_state, "pending, running, done or failed")
      ->check(CLI::IsMember({"pending", "running", "done", "failed"}));
  jobs_cmd->add_option("--history", history_id, "only jobs of this history id");
  auto* show_cmd = app.add_subcommand("show", "one job: directory, job.json, result, attempts");
  show_cmd->add_option("--db", db, "database")->required();
  show_cmd->add_option("job", job_key, "job id or hash prefix")->required();
  auto* retry_cmd = app.add_subcommand("retry", "queue failed jobs again (all, or those named)");
  retry_cmd->add_option("--db", db, "database")->required();
  retry_cmd->add_option("jobs", job_keys, "job ids or hash prefixes (default: every failed job)");
  auto* clean_cmd =
      app.add_subcommand("clean", "delete run files no result needs (results and packings stay)");
  clean_cmd->add_option("--db", db, "database")->required();
  clean_cmd->add_flag("--dry-run", dry_run_clean, "only say what would be deleted");
  std::string study_file;
  auto* validate_cmd = app.add_subcommand(
      "validate", "check a study file and every job it starts with, as run does");
  validate_cmd->add_option("study", study_file, "study JSON file")->required();
  validate_cmd->add_option("--worker", worker, "path of jamlab-worker (default: beside jamlab)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and --version exit 0; every mistake on the command line exits 2, as a bad study.
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadStudy;
  }
  std::vector<spdlog::sink_ptr> sinks = {std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!log_file.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file));
    } catch (const spdlog::spdlog_ex& e) {
      std::cerr << "--log-file: " << log_file << ": " << e.what() << "\n";
      return kExitBadStudy;
    }
  }
  auto logger = std::make_shared<spdlog::logger>("jamlab", sinks.begin(), sinks.end());
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("%H:%M:%S %^%l%$ %v");

  try {
    if (*run_cmd) {
      if (jobs > 0) run.jobs = jobs;
      if (!worker.empty()) run.worker = worker;
      if (!runs_dir.empty()) run.runs_dir = runs_dir;
      for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      std::signal(SIGHUP, on_signal);
      return run_command(run, g_interrupt);
    }
    if (*status_cmd) return status_command(db);
    if (*report_cmd)
      return html_out.empty() ? report_command(db) : html_report_command(db, html_out);
    if (*export_cmd) return export_command(db, table, format, out_file);
    if (*jobs_cmd)
      return jobs_command(
          db, job_state.empty() ? std::nullopt : std::optional<std::string>(job_state),
          jobs_cmd->count("--history") ? std::optional<std::int64_t>(history_id) : std::nullopt);
    if (*show_cmd) return show_command(db, job_key);
    if (*retry_cmd) return retry_command(db, job_keys);
    if (*clean_cmd) return clean_command(db, dry_run_clean);
    if (*validate_cmd)
      return validate_command(
          study_file, worker.empty() ? std::nullopt : std::optional<std::filesystem::path>(worker));
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitError;
  }
  return kExitError;
}
