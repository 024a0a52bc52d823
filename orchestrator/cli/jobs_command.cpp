// jamlab jobs / show / retry / clean: the jobs of a database as a signac or Snakemake user
// expects to inspect and tidy them.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "store/cleanup_candidates.hpp"
#include "store/job_queries.hpp"
#include "store/job_retry.hpp"

namespace jamlab::orch {
namespace {

std::string dash_or(const std::optional<std::string>& v) {
  return v ? *v : "-";
}
std::string dash_or(const std::optional<std::int64_t>& v) {
  return v ? std::to_string(*v) : "-";
}
std::string dash_or(const std::optional<double>& v, const char* format) {
  return v ? fmt::format(fmt::runtime(format), *v) : "-";
}

// A job by its integer id, or by a prefix of its hash (unique, at least 4 hex digits).
std::optional<std::int64_t> find_job(Db& db, const std::string& key) {
  const bool numeric = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
  if (numeric) {
    const auto id = static_cast<std::int64_t>(std::stoll(key));
    if (job_exists(db, id)) return id;
  }
  if (key.size() < 4) {
    spdlog::error("JOB: '{}': no job with that id, and a hash prefix needs 4 or more digits", key);
    return std::nullopt;
  }
  const std::vector<JobHashMatch> found = jobs_by_hash_prefix(db, key, 3);
  if (found.size() == 1) return found[0].id;
  if (found.empty())
    spdlog::error("JOB: '{}': no job has this id or hash prefix", key);
  else
    spdlog::error("JOB: '{}': several jobs match ({}, {}, ...); give more digits", key,
                  found[0].hash.substr(0, 12), found[1].hash.substr(0, 12));
  return std::nullopt;
}

std::uintmax_t tree_bytes(const std::filesystem::path& dir) {
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  return bytes;
}

void print_uses(Db& db, std::int64_t id) {
  for (const JobUse& u : job_uses(db, id))
    std::cout << fmt::format(
        "  used by study {} v{}, stage {}, as {}{}\n", u.study, u.version, u.stage, u.role,
        u.history_id ? fmt::format(", history {} {}", *u.history_id, u.history_label) : "");
}

// Prints the attempts; returns the directory of the last one ("" when none ran).
std::string print_attempts(Db& db, std::int64_t id) {
  std::string last_dir;
  std::cout << "attempts:\n";
  for (const AttemptSummary& a : job_attempts(db, id)) {
    last_dir = a.work_dir;
    std::cout << fmt::format("  {} {:<9} reason {} exit {} {} -> {}\n    dir {}{}{}\n", a.number,
                             a.state, dash_or(a.reason), dash_or(a.exit_code), a.started_at,
                             dash_or(a.ended_at), a.work_dir,
                             a.resume_from ? "\n    resumed from " + *a.resume_from : "",
                             !a.message || a.message->empty() ? "" : "\n    " + *a.message);
  }
  return last_dir;
}

void print_result(Db& db, std::int64_t id) {
  const std::optional<ResultSummary> r = job_result(db, id);
  if (!r) {
    std::cout << "result: none yet\n";
    return;
  }
  std::cout << fmt::format(
      "result: {} {}, phi {}, P {} Pa, Z {}, floaters {}, {} steps in {} s{}\n", r->status,
      dash_or(r->classification), dash_or(r->phi, "{:.6f}"), dash_or(r->pressure, "{:.6g}"),
      dash_or(r->z, "{:.4f}"), dash_or(r->floater_fraction, "{:.4f}"), dash_or(r->steps),
      dash_or(r->wall_time, "{:.1f}"),
      !r->message || r->message->empty() ? "" : "\n  " + *r->message);
}

}  // namespace

int jobs_command(const std::filesystem::path& file, const std::optional<std::string>& state,
                 const std::optional<std::int64_t>& history) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  const std::vector<JobListRow> jobs = list_jobs(*db, state, history);
  std::cout << fmt::format(
      "{:>6} {:<12} {:<8} {:>3} {:>7} {:<8} {:>10} {:<14} {:<9} {:>11} {:>6}\n", "id", "hash",
      "state", "try", "history", "role", "phi target", "status", "class", "P [Pa]", "Z");
  for (const JobListRow& j : jobs) {
    // A failed job shows why instead of its result's status.
    const std::string status = j.failure_reason ? *j.failure_reason : dash_or(j.result_status);
    std::cout << fmt::format(
        "{:>6} {:<12} {:<8} {:>3} {:>7} {:<8} {:>10} {:<14} {:<9} {:>11} {:>6}\n", j.id,
        j.hash_prefix, j.state, j.attempts, dash_or(j.history), dash_or(j.role),
        dash_or(j.phi_target, "{:.6g}"), status, dash_or(j.classification),
        dash_or(j.pressure, "{:.4g}"), dash_or(j.z, "{:.3f}"));
  }
  std::cout << jobs.size() << " job(s)\n";
  return kExitOk;
}

int show_command(const std::filesystem::path& file, const std::string& key) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  auto id = find_job(*db, key);
  if (!id) return kExitError;
  const JobDetail j = job_detail(*db, *id);
  std::cout << fmt::format("job {} ({}): {}, {} attempt(s), {} counted failure(s){}\n", *id, j.hash,
                           j.state, j.attempts, j.failures,
                           j.failure_reason ? ", failed: " + *j.failure_reason : "");
  print_uses(*db, *id);
  const std::string last_dir = print_attempts(*db, *id);
  print_result(*db, *id);
  if (!last_dir.empty()) std::cout << "directory: " << last_dir << "\n";
  std::cout << "job.json:\n" << j.spec.dump(2) << "\n";
  return kExitOk;
}

int retry_command(const std::filesystem::path& file, const std::vector<std::string>& keys) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  std::vector<std::int64_t> ids;
  if (keys.empty()) {
    ids = failed_job_ids(*db);
  } else {
    for (const auto& k : keys) {
      auto id = find_job(*db, k);
      if (!id) return kExitError;
      ids.push_back(*id);
    }
  }
  const RetryOutcome outcome = retry_failed_jobs(*db, ids);
  for (const RetrySkipped& s : outcome.skipped)
    spdlog::warn("job {} is {}, not failed: left as it is", s.job, s.state);
  std::cout << outcome.queued
            << " failed job(s) queued again; `jamlab run` with the study runs them\n";
  return kExitOk;
}

int clean_command(const std::filesystem::path& file, bool dry_run) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  const std::set<std::int64_t> superseded = jobs_only_superseded_versions_use(*db);
  std::uintmax_t freed = 0;
  int dirs = 0;
  const std::set<std::string> keep = {"result.json", "final.extxyz", "contacts.csv"};
  for (const DoneJobAttempt& a : attempts_of_done_jobs(*db)) {
    const std::filesystem::path dir = a.work_dir;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    if (!a.kept) {
      freed += tree_bytes(dir);
      ++dirs;
      if (!dry_run) std::filesystem::remove_all(dir, ec);
      continue;
    }
    if (!superseded.count(a.job)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (keep.count(entry.path().filename().string())) continue;
      freed += entry.is_regular_file(ec) ? entry.file_size(ec) : tree_bytes(entry.path());
      if (!dry_run) std::filesystem::remove_all(entry.path(), ec);
    }
  }
  std::cout << fmt::format(
      "{} {:.1f} MB: {} attempt director{} of done jobs that are not their result's, and the "
      "checkpoints and logs of {} job(s) only superseded study versions use\n",
      dry_run ? "would free" : "freed", static_cast<double>(freed) / 1e6, dirs,
      dirs == 1 ? "y" : "ies", superseded.size());
  return kExitOk;
}

}  // namespace jamlab::orch
