#pragma once
// Shared by the reliability tests: running `jamlab` as a child process, reading a database
// without creating it, fingerprints of everything a study computed, and a scan of every
// numeric value in a database.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../orchestrator/test_support.hpp"
#include "support/child_process.hpp"

namespace jamlab::orch::rel {

namespace fs = std::filesystem;
using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;
using test::TempDir;

inline fs::path fault_worker() {
  return test::source_dir() / "tests/reliability/fault_worker.sh";
}
inline std::string jamlab() {
  return (test::bin_dir() / "jamlab").string();
}

// fault_worker.sh's settings for the next workers: all three are set or cleared together, so
// one test's plan or ledger (in a directory already removed) never leaks into the next test
// when they share a process.
inline void fault_env(const std::string& plan, const std::string& sleep_s,
                      const std::string& ledger = "") {
  for (auto [name, value] : {std::pair<const char*, const std::string*>{"FAULT_PLAN", &plan},
                             {"FAULT_SLEEP", &sleep_s},
                             {"FAULT_LEDGER", &ledger}}) {
    if (value->empty())
      ::unsetenv(name);
    else
      ::setenv(name, value->c_str(), 1);
  }
}

// The long variant (more kills, more fuzz executions): JAMLAB_RELIABILITY_LONG=1.
inline bool long_run() {
  const char* v = std::getenv("JAMLAB_RELIABILITY_LONG");
  return v && *v && std::string(v) != "0";
}

// Non-blocking: the exit code once the process has ended.
inline std::optional<int> poll_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) != pid) return std::nullopt;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A plain sqlite3 connection that never creates the file (the tests watch a database that
// jamlab is creating) and never writes.
class Reader {
 public:
  explicit Reader(const fs::path& file) {
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    } else {
      sqlite3_busy_timeout(db_, 5000);
    }
  }
  ~Reader() { sqlite3_close(db_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  bool ok() const { return db_ != nullptr; }
  sqlite3* handle() { return db_; }
  // The first column of the first row as an integer; nullopt on any error (no table yet).
  std::optional<long long> scalar(const std::string& sql) {
    if (!db_) return std::nullopt;
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      sqlite3_finalize(st);
      return std::nullopt;
    }
    std::optional<long long> v;
    if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return v;
  }
  // Every row of a query, columns joined with '|' (NULL as "NULL", reals with 17 digits).
  std::vector<std::string> rows(const std::string& sql, std::string* error = nullptr) {
    std::vector<std::string> out;
    sqlite3_stmt* st = nullptr;
    if (!db_ || sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      if (error) *error = db_ ? sqlite3_errmsg(db_) : "not open";
      sqlite3_finalize(st);
      return out;
    }
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      std::string line;
      for (int i = 0; i < sqlite3_column_count(st); ++i) {
        if (i) line += '|';
        switch (sqlite3_column_type(st, i)) {
          case SQLITE_NULL:
            line += "NULL";
            break;
          case SQLITE_FLOAT: {
            char buf[40];
            std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(st, i));
            line += buf;
            break;
          }
          default:
            line += reinterpret_cast<const char*>(sqlite3_column_text(st, i));
        }
      }
      out.push_back(line);
    }
    if (rc != SQLITE_DONE && error) *error = sqlite3_errmsg(db_);
    sqlite3_finalize(st);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

// Everything a study computed, independent of row ids, timestamps, attempt numbers and
// absolute paths: every job (by its spec) with every column of its result, its scalar
// measurements and distributions, every bisection (bracket, phi_c) with its probes, and every
// fit (all parameters and the points, job ids replaced by job hashes). Each entry is one row.
inline std::vector<std::string> study_fingerprint(const fs::path& file) {
  Reader db(file);
  std::vector<std::string> out;
  auto add = [&](const std::string& tag, const std::string& sql) {
    std::string error;
    for (auto& r : db.rows(sql, &error)) out.push_back(tag + ": " + r);
    if (!error.empty()) out.push_back(tag + ": ERROR " + error);
  };
  const std::string spec = "json_remove(j.spec, '$.protocol.start.path')";
  add("job",
      "SELECT " + spec +
          " AS s, j.state, j.failure_reason, r.status, r.message, r.classification, r.phi, r.box,"
          " r.pressure, r.kinetic_pressure, r.z, r.floater_fraction, r.contacts, r.kinetic_energy,"
          " r.rotational_kinetic_energy, r.max_overlap, r.max_overlap_ratio, r.steps,"
          " r.compression_steps, r.relax_steps, r.sim_time, r.dt, r.wall_time,"
          " r.particle_steps_per_second, json_remove(r.raw, '$.job.protocol.start.path'),"
          " b.component, b.version, b.git_commit"
          " FROM jobs j LEFT JOIN results r ON r.job_id=j.id"
          " LEFT JOIN builds b ON b.id=r.worker_build_id ORDER BY s");
  add("measurement", "SELECT " + spec +
                         " AS s, m.name, m.value FROM measurements m JOIN jobs j ON j.id=m.job_id"
                         " ORDER BY s, m.name");
  add("distribution", "SELECT " + spec +
                          " AS s, d.kind, d.edges, d.\"values\", d.counts FROM distributions d"
                          " JOIN jobs j ON j.id=d.job_id ORDER BY s, d.kind");
  add("bisection",
      "SELECT h.hash, b.status, b.lo, b.hi, b.tolerance, b.probes, b.round, b.phi_c, b.anomalies,"
      " b.message FROM bisections b JOIN histories h ON h.id=b.history_id ORDER BY h.hash");
  add("probe",
      "SELECT h.hash, p.round, p.phi, j.hash, p.jammed, p.anomaly FROM bisection_probes p"
      " JOIN bisections b ON b.id=p.bisection_id JOIN histories h ON h.id=b.history_id"
      " JOIN jobs j ON j.id=p.job_id ORDER BY h.hash, p.round, p.phi");
  add("phi_c", "SELECT * FROM v_phi_c ORDER BY 1, 2, 3, 4");
  add("ensemble",
      "SELECT s.name, e.key, e.label, e.fingerprint, e.n_seeds, e.seeds, e.phi_c_mean, e.phi_c_sd,"
      " e.phi_c_se, e.phi_c_ci68, e.phi_half, e.phi_half_se, e.phi_half_ci68, e.window_width,"
      " e.window_unresolved, e.window_message, e.n_probes, e.fit_status, e.fit_message, e.z_c,"
      " e.z_c_se, e.alpha, e.alpha_se, e.beta, e.beta_se, e.n_points, e.boot_replicates,"
      " e.z_c_lo, e.z_c_hi, e.alpha_lo, e.alpha_hi, e.beta_lo, e.beta_hi, e.contradictions,"
      " (SELECT group_concat(history_id) FROM ensemble_members m WHERE m.ensemble_id = e.id)"
      " FROM ensembles e JOIN stages s ON s.id = e.stage_id ORDER BY s.name, e.key");
  std::map<std::string, std::string> hash_of;
  for (auto& r : db.rows("SELECT id, hash FROM jobs")) {
    auto bar = r.find('|');
    hash_of[r.substr(0, bar)] = r.substr(bar + 1);
  }
  for (auto& r :
       db.rows("SELECT h.hash, f.mode, f.status, f.message, f.phi_c, f.phi_c_se, f.z_c, f.z_c_se,"
               " f.alpha, f.alpha_se, f.a, f.a_se, f.beta, f.beta_se, f.b, f.b_se, f.n_points, "
               "f.points FROM fits f JOIN histories h ON h.id=f.history_id JOIN stages s ON "
               "s.id=f.stage_id ORDER BY h.hash, s.name, f.mode")) {
    auto bar = r.rfind("|[");
    std::string head = bar == std::string::npos ? r : r.substr(0, bar);
    std::string points;
    if (bar != std::string::npos) {
      auto p = nlohmann::json::parse(r.substr(bar + 1), nullptr, false);
      for (auto& pt : p)
        if (pt.is_array() && pt.size() >= 4) pt[3] = hash_of[pt[3].dump()];
      points = p.dump();
    }
    out.push_back("fit: " + head + "|" + points);
  }
  return out;
}

// Every REAL value in every table is finite, and every number in every JSON text is too
// (SQLite stores NaN as NULL, but infinity as itself). Returns the offenders.
inline std::vector<std::string> non_finite_values(const fs::path& file) {
  Reader db(file);
  std::vector<std::string> bad;
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& j, const std::string& where) {
        if (j.is_number_float() && !std::isfinite(j.get<double>())) bad.push_back(where);
        if (j.is_structured())
          for (const auto& v : j) walk(v, where);
      };
  for (const auto& table : db.rows("SELECT name FROM sqlite_master WHERE type='table'")) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db.handle(), ("SELECT * FROM \"" + table + "\"").c_str(), -1, &st,
                           nullptr) != SQLITE_OK) {
      bad.push_back(table + ": cannot read");
      continue;
    }
    while (sqlite3_step(st) == SQLITE_ROW)
      for (int i = 0; i < sqlite3_column_count(st); ++i) {
        std::string where = table + "." + sqlite3_column_name(st, i);
        if (sqlite3_column_type(st, i) == SQLITE_FLOAT &&
            !std::isfinite(sqlite3_column_double(st, i)))
          bad.push_back(where);
        if (sqlite3_column_type(st, i) == SQLITE_TEXT) {
          std::string t = reinterpret_cast<const char*>(sqlite3_column_text(st, i));
          if (!t.empty() && (t[0] == '{' || t[0] == '['))
            walk(nlohmann::json::parse(t, nullptr, false), where);
        }
      }
    sqlite3_finalize(st);
  }
  return bad;
}

inline std::string join(const std::vector<std::string>& v, std::size_t max = 20) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) s += v[i] + "\n";
  return s;
}

}  // namespace jamlab::orch::rel
