#pragma once
// The subcommands of `jamlab`; each returns the process exit code.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jamlab::orch {

struct RunArgs {
  std::filesystem::path study;
  std::filesystem::path db;
  std::optional<int> jobs;
  std::string executor = "local";
  std::optional<std::filesystem::path> worker;
  std::optional<std::filesystem::path> runs_dir;
  bool new_version = false;
  double progress_every_s = 30;  // progress lines without a terminal [s]
  std::string command_line;
  // --executor slurm: set options override the study's execution.slurm.
  struct SlurmOverrides {
    std::optional<std::string> partition, time_limit;
    std::optional<int> cpus_per_task, array_limit, signal_lead_s;
    std::vector<std::string> sbatch_args;
    std::optional<double> poll_s;
  } slurm;
};

// Exit codes of `jamlab` (docs/orchestrator.md); a bad command line is kExitBadStudy too.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadStudy = 2;
inline constexpr int kExitRefused = 3;     // study conflict, database busy or too new
inline constexpr int kExitIncomplete = 4;  // finished with failed jobs
inline constexpr int kExitInterrupted = 130;

// `interrupt` counts the signals received (SIGINT, SIGTERM, SIGHUP): Scheduler's protocol.
int run_command(const RunArgs& args, const std::atomic<int>& interrupt);
int status_command(const std::filesystem::path& db);
// study: only that study's ensembles and histories (a database can hold several that share
// jobs); empty: all of them.
int report_command(const std::filesystem::path& db, const std::string& study);
// Runs tools/report-html (Python 3 with matplotlib) on the database.
int html_report_command(const std::filesystem::path& db, const std::filesystem::path& out,
                        const std::string& study);
// format: csv | json (an array of objects, NULL as null); out: a file, or stdout when empty.
int export_command(const std::filesystem::path& db, const std::string& table,
                   const std::string& format, const std::filesystem::path& out);
// Inspecting and tidying jobs (cli/jobs_command.cpp). JOB is an integer id or a hash prefix.
int jobs_command(const std::filesystem::path& db, const std::optional<std::string>& state,
                 const std::optional<std::int64_t>& history);
int show_command(const std::filesystem::path& db, const std::string& job);
// Failed jobs (all, or those named) back to pending with a fresh retry budget.
int retry_command(const std::filesystem::path& db, const std::vector<std::string>& jobs);
// Deletes what no result needs: attempt directories of done jobs other than their result's,
// and all but result.json, final.extxyz and contacts.csv of jobs only superseded versions use.
int clean_command(const std::filesystem::path& db, bool dry_run);
// The study parser and the worker's check of every job the study starts with, as `run`.
int validate_command(const std::filesystem::path& study,
                     const std::optional<std::filesystem::path>& worker);

// Where jamlab-worker is: --worker, $JAMLAB_WORKER, or beside this executable.
std::filesystem::path find_worker(const std::optional<std::filesystem::path>& given);

}  // namespace jamlab::orch
