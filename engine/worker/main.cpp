// jamlab-worker: runs one job (docs/worker-contract.md).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "contract/exit_code.hpp"
#include "contract/worker_errors.hpp"
#include "contract/worker_result.hpp"
#include "core/job.hpp"
#include "core/run_job.hpp"
#include "jamlab/version.hpp"
#include "measure/analyze_command.hpp"
#include "measure/measure_all.hpp"
#include "measure/measure_settings.hpp"
#include "measure/packing_io.hpp"
#include "worker/result_file.hpp"
#include "worker/spare.hpp"

using jamlab::contract::ExitCode;
using jamlab::contract::ResultStatus;

namespace {

std::atomic<bool> g_yield{false};
extern "C" void on_usr1(int) {
  g_yield.store(true);
}

nlohmann::json raw_job(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (...) {
    return nullptr;
  }
}

int run_command(const std::string& job_path, const std::string& out_dir, int threads) {
  using namespace jamlab;
  // The worker's own time from here to its result, measurements and files included, so that
  // the orchestrator's overhead can be told apart from the workers' (docs/performance.md).
  const auto process_start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);
  JobSpec job;
  measure::MeasureSettings settings;
  try {
    job = read_job_file(job_path);
    try {
      settings = measure::parse_measure_settings(job.measure);
    } catch (const InputError& e) {
      throw;
    } catch (const std::exception& e) {
      throw InputError("measure", e.what());
    }
  } catch (const InputError& e) {
    spdlog::error("bad input: {}", e.what());
    contract::write_worker_result(out_dir, error_json(raw_job(job_path), e.what(), e.field()));
    return contract::code(ExitCode::bad_input);
  }
  std::signal(SIGUSR1, on_usr1);
  RunHooks hooks;
  hooks.yield = &g_yield;
  hooks.threads = threads;
  RunOutcome out;
  try {
    out = run_job(job, out_dir, hooks);
  } catch (const InputError& e) {
    spdlog::error("bad input: {}", e.what());
    contract::write_worker_result(out_dir, error_json(job.resolved(), e.what(), e.field()));
    return contract::code(ExitCode::bad_input);
  }
  nlohmann::json measurements = nlohmann::json::object();
  if (out.status != ResultStatus::unstable) {
    measurements = measure::measure_all(out.packing, settings);
    measure::write_extxyz(out_dir + "/final.extxyz", out.packing, out.extras);
    measure::write_contacts_csv(out_dir + "/contacts.csv", out.packing);
  }
  nlohmann::json result = result_json(job, out, measurements);
  result["process_wall_time"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count();
  // The thread count sets the order of the force sums, so it belongs to the result's provenance:
  // bit-identical for a given count, not across counts (docs/orchestrator.md).
  result["threads"] = threads;
  contract::write_worker_result(out_dir, result);
  if (out.status == ResultStatus::unstable) {
    spdlog::error("unstable: {}", out.message);
    return contract::code(ExitCode::unstable);
  }
  spdlog::info(
      "{} ({}): phi = {:.6f}, P = {:.6g} Pa, Z = {}, {} steps in {:.2f} s ({:.3g} "
      "particle-steps/s)",
      contract::name(out.status), out.classification ? contract::name(*out.classification) : "-",
      out.phi, out.pressure, measurements["coordination"]["z"].dump(), out.steps, out.wall_time,
      out.wall_time > 0 ? out.steps * double(job.scene.n) / out.wall_time : 0.0);
  return code(out.status == ResultStatus::yielded ? ExitCode::yielded : ExitCode::ok);
}

// What the command line sets: the global options, then each subcommand and its own.
struct CommandLine {
  std::string log_level = "info";
  std::string job_path, out_dir, run_dir, settings_path;
  int threads = 1;
  CLI::App* run = nullptr;
  CLI::App* validate = nullptr;
  CLI::App* analyze = nullptr;
};

// Binds the options to `cl`, which must outlive the parse.
void define_command_line(CLI::App& app, CommandLine& cl) {
  app.set_version_flag("--version",
                       std::string(jamlab::kVersion) + " (" + jamlab::kGitCommit + ")");
  app.require_subcommand(1);
  app.add_option("--log-level", cl.log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  cl.run = app.add_subcommand("run", "run JOB.json, writing results into --out DIR");
  cl.run->add_option("job", cl.job_path, "job file (JSON)")->required()->check(CLI::ExistingFile);
  cl.run->add_option("--out", cl.out_dir, "output directory")->required();
  cl.run
      ->add_option("--threads", cl.threads, "OpenMP threads (results are bit-identical per count)")
      ->check(CLI::Range(1, 1024));
  cl.validate = app.add_subcommand("validate", "check a job file without running it");
  cl.validate->add_option("job", cl.job_path, "job file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cl.analyze = app.add_subcommand("analyze", "recompute the measurements of a finished run");
  cl.analyze->add_option("dir", cl.run_dir, "run directory with final.extxyz and contacts.csv")
      ->required()
      ->check(CLI::ExistingDirectory);
  cl.analyze->add_option("--settings", cl.settings_path, "measurement settings (JSON object)");
}

// Parses argv, or a spare's command line when it was handed one. nullopt on success, else
// the code to exit with (0 after --help or --version).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                      std::vector<std::string> spare_args) {
  try {
    if (spare_args.empty()) {
      app.parse(argc, argv);
    } else {
      std::reverse(spare_args.begin(), spare_args.end());  // CLI11 takes them last first
      app.parse(spare_args);
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : jamlab::contract::code(ExitCode::bad_input);
  }
  return std::nullopt;
}

void start_logging(const std::string& log_level) {
  auto logger = spdlog::stderr_color_mt("jamlab");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
}

// Checks a job as run would read it, and prints it resolved (defaults filled in).
int validate_command(const std::string& job_path) {
  const jamlab::JobSpec job = jamlab::read_job_file(job_path);
  jamlab::measure::parse_measure_settings(job.measure);
  jamlab::check_start(job);  // the start file, read and checked as run would
  std::cout << job.resolved().dump(2) << "\n";
  return jamlab::contract::code(ExitCode::ok);
}

// Runs the chosen subcommand; what escapes it becomes the contract's exit code.
int run_subcommand(const CommandLine& cl) {
  try {
    if (*cl.run) return run_command(cl.job_path, cl.out_dir, cl.threads);
    if (*cl.validate) return validate_command(cl.job_path);
    if (*cl.analyze) return jamlab::measure::run_analyze(cl.run_dir, cl.settings_path, std::cout);
  } catch (const jamlab::InputError& e) {
    spdlog::error("bad input: {}", e.what());
    return jamlab::contract::code(ExitCode::bad_input);
  } catch (const jamlab::measure::FileFormatError& e) {
    spdlog::error("bad input: {}", e.what());
    return jamlab::contract::code(ExitCode::bad_input);
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return jamlab::contract::code(ExitCode::internal);
  }
  return jamlab::contract::code(ExitCode::ok);
}

}  // namespace

int main(int argc, char** argv) {
  // A spare (worker/spare.hpp) is started before its job and is handed its command line.
  std::vector<std::string> spare_args;
  if (argc == 2 && std::string_view(argv[1]) == "--spare") {
    auto job = jamlab::await_spare_job();
    if (const int* code = std::get_if<int>(&job)) return *code;
    spare_args = std::move(std::get<std::vector<std::string>>(job));
  }
  CLI::App app{"jamlab-worker: one compress-and-relax run of soft spheres"};
  CommandLine cl;
  define_command_line(app, cl);
  if (const std::optional<int> code = parse_command_line(app, argc, argv, std::move(spare_args)))
    return *code;
  start_logging(cl.log_level);
  return run_subcommand(cl);
}
