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
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

std::string value_or_dash(const Statement& q, int col, const char* format = "{}") {
  if (q.is_null(col)) return "-";
  if (q.type(col) == SQLITE_FLOAT) return fmt::format(fmt::runtime(format), q.real(col));
  return q.text(col);
}

// A job by its integer id, or by a prefix of its hash (unique, at least 4 hex digits).
std::optional<std::int64_t> find_job(Db& db, const std::string& key) {
  const bool numeric = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
  if (numeric) {
    Statement q(db, "SELECT id FROM jobs WHERE id = ?");
    q.bind(1, static_cast<std::int64_t>(std::stoll(key)));
    if (q.step()) return q.int64(0);
  }
  if (key.size() < 4) {
    spdlog::error("JOB: '{}': no job with that id, and a hash prefix needs 4 or more digits", key);
    return std::nullopt;
  }
  Statement q(db, "SELECT id, hash FROM jobs WHERE hash LIKE ? || '%' ORDER BY id LIMIT 3");
  q.bind(1, key);
  std::vector<std::pair<std::int64_t, std::string>> found;
  while (q.step()) found.emplace_back(q.int64(0), q.text(1));
  if (found.size() == 1) return found[0].first;
  if (found.empty())
    spdlog::error("JOB: '{}': no job has this id or hash prefix", key);
  else
    spdlog::error("JOB: '{}': several jobs match ({}, {}, ...); give more digits", key,
                  found[0].second.substr(0, 12), found[1].second.substr(0, 12));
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

}  // namespace

int jobs_command(const std::filesystem::path& file, const std::optional<std::string>& state,
                 const std::optional<std::int64_t>& history) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  Statement q(*db,
              "SELECT j.id, substr(j.hash, 1, 12), j.state, j.attempts, u.history_id, u.role,"
              " json_extract(j.spec, '$.protocol.phi'), r.status, r.classification, r.pressure,"
              " r.z, j.failure_reason FROM jobs j"
              " LEFT JOIN (SELECT job_id, MIN(history_id) AS history_id, MIN(role) AS role"
              "  FROM job_uses GROUP BY job_id) u ON u.job_id = j.id"
              " LEFT JOIN results r ON r.job_id = j.id"
              " WHERE (?1 IS NULL OR j.state = ?1) AND (?2 IS NULL OR j.id IN"
              "  (SELECT job_id FROM job_uses WHERE history_id = ?2))"
              " ORDER BY j.id");
  if (state) q.bind(1, *state);
  if (history) q.bind(2, *history);
  std::cout << fmt::format(
      "{:>6} {:<12} {:<8} {:>3} {:>7} {:<8} {:>10} {:<14} {:<9} {:>11} {:>6}\n", "id", "hash",
      "state", "try", "history", "role", "phi target", "status", "class", "P [Pa]", "Z");
  int n = 0;
  while (q.step()) {
    ++n;
    std::string status = value_or_dash(q, 7);
    if (!q.is_null(11)) status = q.text(11);
    std::cout << fmt::format(
        "{:>6} {:<12} {:<8} {:>3} {:>7} {:<8} {:>10} {:<14} {:<9} {:>11} {:>6}\n", q.int64(0),
        q.text(1), q.text(2), q.int64(3), value_or_dash(q, 4), value_or_dash(q, 5),
        value_or_dash(q, 6, "{:.6g}"), status, value_or_dash(q, 8), value_or_dash(q, 9, "{:.4g}"),
        value_or_dash(q, 10, "{:.3f}"));
  }
  std::cout << n << " job(s)\n";
  return kExitOk;
}

int show_command(const std::filesystem::path& file, const std::string& key) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  auto id = find_job(*db, key);
  if (!id) return kExitError;
  Statement j(*db,
              "SELECT hash, state, attempts, failures, failure_reason, spec FROM jobs"
              " WHERE id = ?");
  j.bind(1, *id);
  j.step();
  std::cout << fmt::format("job {} ({}): {}, {} attempt(s), {} counted failure(s){}\n", *id,
                           j.text(0), j.text(1), j.int64(2), j.int64(3),
                           j.is_null(4) ? "" : ", failed: " + j.text(4));
  Statement uses(*db,
                 "SELECT s.name, s.version, st.name, u.role, h.id, h.label FROM job_uses u"
                 " JOIN stages st ON st.id = u.stage_id JOIN studies s ON s.id = st.study_id"
                 " LEFT JOIN histories h ON h.id = u.history_id WHERE u.job_id = ?");
  uses.bind(1, *id);
  while (uses.step())
    std::cout << fmt::format(
        "  used by study {} v{}, stage {}, as {}{}\n", uses.text(0), uses.int64(1), uses.text(2),
        uses.text(3),
        uses.is_null(4) ? "" : fmt::format(", history {} {}", uses.int64(4), uses.text(5)));
  Statement a(*db,
              "SELECT number, state, reason, exit_code, started_at, ended_at, work_dir,"
              " resume_from, message FROM attempts WHERE job_id = ? ORDER BY number");
  a.bind(1, *id);
  std::string last_dir;
  std::cout << "attempts:\n";
  while (a.step()) {
    last_dir = a.text(6);
    std::cout << fmt::format("  {} {:<9} reason {} exit {} {} -> {}\n    dir {}{}{}\n", a.int64(0),
                             a.text(1), value_or_dash(a, 2), value_or_dash(a, 3), a.text(4),
                             value_or_dash(a, 5), a.text(6),
                             a.is_null(7) ? "" : "\n    resumed from " + a.text(7),
                             a.is_null(8) || a.text(8).empty() ? "" : "\n    " + a.text(8));
  }
  Statement r(*db,
              "SELECT status, classification, phi, pressure, z, floater_fraction, steps,"
              " wall_time, message FROM results WHERE job_id = ?");
  r.bind(1, *id);
  if (r.step())
    std::cout << fmt::format(
        "result: {} {}, phi {}, P {} Pa, Z {}, floaters {}, {} steps in {} s{}\n", r.text(0),
        value_or_dash(r, 1), value_or_dash(r, 2, "{:.6f}"), value_or_dash(r, 3, "{:.6g}"),
        value_or_dash(r, 4, "{:.4f}"), value_or_dash(r, 5, "{:.4f}"), value_or_dash(r, 6),
        value_or_dash(r, 7, "{:.1f}"), r.is_null(8) || r.text(8).empty() ? "" : "\n  " + r.text(8));
  else
    std::cout << "result: none yet\n";
  if (!last_dir.empty()) std::cout << "directory: " << last_dir << "\n";
  std::cout << "job.json:\n" << nlohmann::json::parse(j.text(5)).dump(2) << "\n";
  return kExitOk;
}

int retry_command(const std::filesystem::path& file, const std::vector<std::string>& keys) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  std::vector<std::int64_t> ids;
  if (keys.empty()) {
    Statement q(*db, "SELECT id FROM jobs WHERE state = 'failed' ORDER BY id");
    while (q.step()) ids.push_back(q.int64(0));
  } else {
    for (const auto& k : keys) {
      auto id = find_job(*db, k);
      if (!id) return kExitError;
      ids.push_back(*id);
    }
  }
  Transaction tx(*db);
  int n = 0;
  for (std::int64_t id : ids) {
    Statement s(*db, "SELECT state, failure_reason FROM jobs WHERE id = ?");
    s.bind(1, id);
    s.step();
    if (s.text(0) != "failed") {
      spdlog::warn("job {} is {}, not failed: left as it is", id, s.text(0));
      continue;
    }
    // A fresh retry budget: the next run gives it execution.max_attempts tries again.
    Statement u(*db,
                "UPDATE jobs SET state = 'pending', failures = 0, failure_reason = NULL,"
                " updated_at = ? WHERE id = ?");
    u.bind(1, now_iso()).bind(2, id);
    u.run();
    Statement e(*db, "INSERT INTO events (at, kind, job_id, detail) VALUES (?, 'job.retry', ?, ?)");
    e.bind(1, now_iso())
        .bind(2, id)
        .bind(3, nlohmann::json{{"was", s.opt_text(1).value_or("")}}.dump());
    e.run();
    ++n;
  }
  tx.commit();
  std::cout << n << " failed job(s) queued again; `jamlab run` with the study runs them\n";
  return kExitOk;
}

int clean_command(const std::filesystem::path& file, bool dry_run) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  // Jobs that only superseded study versions use: their checkpoints and logs go, the
  // packing and the result stay.
  std::set<std::int64_t> superseded;
  Statement old(*db,
                "SELECT DISTINCT u.job_id FROM job_uses u JOIN stages st ON st.id = u.stage_id"
                " JOIN studies s ON s.id = st.study_id"
                " WHERE s.version < (SELECT MAX(version) FROM studies WHERE name = s.name)"
                " AND u.job_id NOT IN (SELECT u2.job_id FROM job_uses u2"
                "  JOIN stages st2 ON st2.id = u2.stage_id JOIN studies s2 ON s2.id = st2.study_id"
                "  WHERE s2.version = (SELECT MAX(version) FROM studies WHERE name = s2.name))");
  while (old.step()) superseded.insert(old.int64(0));
  // Attempts of done jobs other than the one whose result was kept: a cancelled, failed or
  // yielded try is of no further use once the job is done.
  Statement a(*db,
              "SELECT a.job_id, a.work_dir, a.id = r.attempt_id FROM attempts a"
              " JOIN jobs j ON j.id = a.job_id LEFT JOIN results r ON r.job_id = a.job_id"
              " WHERE j.state = 'done'");
  std::uintmax_t freed = 0;
  int dirs = 0;
  const std::set<std::string> keep = {"result.json", "final.extxyz", "contacts.csv"};
  while (a.step()) {
    const std::filesystem::path dir = a.text(1);
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    const bool kept_attempt = a.int64(2) != 0;
    if (!kept_attempt) {
      freed += tree_bytes(dir);
      ++dirs;
      if (!dry_run) std::filesystem::remove_all(dir, ec);
      continue;
    }
    if (!superseded.count(a.int64(0))) continue;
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
