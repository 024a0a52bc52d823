// Storage faults and concurrent readers: a sqlite3 reader holding a read transaction for the
// whole run, a read-only runs directory, a full disk (a 2 MB tmpfs), a database written by a
// newer schema and a study changed under an existing database. Where the test cannot mount a
// tmpfs (no privilege in a container) it is skipped with the reason; docs/reliability.md,
// describes the same test by hand.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "db/db.hpp"
#include "db/migrations.hpp"
#include "reliability_support.hpp"
#include "util/sha256.hpp"

namespace jamlab::orch::rel {
namespace {

const char* kGrid = R"({
  "name": "store", "seed": 2, "base": {"scene": {"n": 10}, "protocol": {"rate": 0.01}},
  "execution": {"max_attempts": 3, "timeout_s": 120, "hang_s": 30},
  "stages": [
    {"name": "phi_c", "kind": "bisection", "lo": 0.55, "hi": 0.70, "tolerance": 0.02},
    {"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.60, 0.61, 0.62, 0.63, 0.65, 0.66]}}
  ]})";

std::vector<std::string> run_cmd(const TempDir& dir, const fs::path& db,
                                 std::optional<fs::path> runs = std::nullopt) {
  std::vector<std::string> c = {jamlab(), "run",       (dir / "study.json").string(),
                                "--db",   db.string(), "--jobs",
                                "1",      "--worker",  fault_worker().string()};
  if (runs) {
    c.push_back("--runs-dir");
    c.push_back(runs->string());
  }
  return c;
}

std::string file_hash(const fs::path& p) {
  return sha256_hex(slurp(p));
}

// A tmpfs mounted for the scope of a test; ok() is false (with why()) where mounting is not
// allowed.
class Tmpfs {
 public:
  Tmpfs(const fs::path& where, const std::string& options) : where_(where) {
    fs::create_directories(where);
    if (::mount("tmpfs", where.c_str(), "tmpfs", 0, options.c_str()) == 0)
      mounted_ = true;
    else
      why_ = std::string("mount -t tmpfs -o ") + options + " failed: " + std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(where_.c_str(), MNT_DETACH);
  }
  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }
  bool remount(bool read_only) {
    for (int i = 0; i < 100; ++i) {  // EBUSY while a file is open for writing
      if (::mount("tmpfs", where_.c_str(), "tmpfs", MS_REMOUNT | (read_only ? MS_RDONLY : 0),
                  nullptr) == 0)
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

 private:
  fs::path where_;
  bool mounted_ = false;
  std::string why_;
};

TEST(Reliability, SqliteReaderHoldingAReadTransactionDoesNotStopTheStudy) {
  TempDir dir;
  std::ofstream(dir / "study.json") << kGrid;
  const fs::path db = dir / "r.db";
  fault_env("", "0.1");
  // Create the database (schema, nothing recorded), then open the read transaction first.
  auto dry = run_cmd(dir, db);
  dry.push_back("--executor");
  dry.push_back("dry-run");
  ASSERT_EQ(run(dry, dir / "dry.log"), 0) << slurp(dir / "dry.log");
  // The sqlite3 shell when there is one (what a user would run), else the library.
  FILE* shell = nullptr;
  if (::access("/usr/bin/sqlite3", X_OK) == 0) {
    shell =
        ::popen(("/usr/bin/sqlite3 " + db.string() + " > " + (dir / "shell.out").string() + " 2>&1")
                    .c_str(),
                "w");
    ASSERT_NE(shell, nullptr);
    std::fputs("BEGIN; SELECT 'jobs before', COUNT(*) FROM jobs;\n", shell);
    std::fflush(shell);
  }
  Reader reader(db);
  ASSERT_TRUE(reader.ok());
  ASSERT_EQ(sqlite3_exec(reader.handle(), "BEGIN", nullptr, nullptr, nullptr), SQLITE_OK);
  ASSERT_EQ(reader.scalar("SELECT COUNT(*) FROM jobs"), 0);
  int rc = run(run_cmd(dir, db), dir / "log");
  // Still inside the transaction: the reader sees its snapshot, not the finished study.
  EXPECT_EQ(reader.scalar("SELECT COUNT(*) FROM jobs"), 0);
  sqlite3_exec(reader.handle(), "COMMIT", nullptr, nullptr, nullptr);
  if (shell) {
    std::fputs(
        "SELECT 'jobs in snapshot', COUNT(*) FROM jobs; COMMIT;\n"
        "SELECT 'jobs after', COUNT(*) FROM jobs;\n",
        shell);
    ::pclose(shell);
  }
  const std::string log = slurp(dir / "log");
  EXPECT_EQ(rc, 0) << log;
  EXPECT_EQ(log.find("locked"), std::string::npos) << log;
  EXPECT_EQ(log.find("busy"), std::string::npos) << log;
  EXPECT_GT(reader.scalar("SELECT COUNT(*) FROM jobs WHERE state='done'").value_or(0), 6);
  if (shell) {
    const std::string out = slurp(dir / "shell.out");
    EXPECT_NE(out.find("jobs in snapshot|0"), std::string::npos) << out;
    EXPECT_EQ(out.find("locked"), std::string::npos) << out;
    std::printf("[reliability] sqlite3 shell held a read transaction for the whole run:\n%s",
                out.c_str());
  }
}

TEST(Reliability, ReadOnlyRunsDirectoryIsAClearErrorAndResumable) {
  TempDir dir;
  std::ofstream(dir / "study.json") << kGrid;
  fault_env("", "0.1");
  Tmpfs runs(dir / "runs", "size=8M");
  if (!runs.ok()) GTEST_SKIP() << runs.why() << " (docs/reliability.md: the manual test)";
  const fs::path db = dir / "ro.db";
  // A first run gets part of the way, then the directory turns read-only.
  pid_t pid = spawn(run_cmd(dir, db, dir / "runs"), dir / "log1");
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    Reader r(db);
    if (r.scalar("SELECT COUNT(*) FROM results").value_or(0) >= 3) break;
  }
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // orphaned workers finish
  ASSERT_TRUE(runs.remount(true)) << "cannot remount read-only";
  const std::string before = file_hash(db);
  int rc = run(run_cmd(dir, db, dir / "runs"), dir / "log2");
  const std::string log = slurp(dir / "log2");
  EXPECT_NE(rc, 0);
  EXPECT_NE(log.find((dir / "runs").string()), std::string::npos) << log;
  EXPECT_NE(log.find("Read-only file system"), std::string::npos) << log;
  EXPECT_EQ(file_hash(db), before) << "the database changed";
  {
    Reader r(db);
    auto ok = r.rows("PRAGMA integrity_check");
    ASSERT_FALSE(ok.empty());
    EXPECT_EQ(ok[0], "ok");
  }
  ASSERT_TRUE(runs.remount(false));
  rc = run(run_cmd(dir, db, dir / "runs"), dir / "log3");
  EXPECT_EQ(rc, 0) << slurp(dir / "log3");
  Reader r(db);
  EXPECT_EQ(r.scalar("SELECT COUNT(*) FROM jobs WHERE state != 'done'"), 0);
  std::printf("[reliability] read-only runs directory: refused with \"%s\"\n",
              log.substr(0, log.find('\n')).c_str());
}

TEST(Reliability, FullDiskStopsTheRunCleanlyAndItResumes) {
  TempDir dir;
  std::ofstream(dir / "study.json") << kGrid;
  fault_env("", "0.2");
  // The reference, on an ordinary disk.
  ASSERT_EQ(run(run_cmd(dir, dir / "ref.db"), dir / "ref.log"), 0) << slurp(dir / "ref.log");
  Tmpfs disk(dir / "disk", "size=2M");
  if (!disk.ok()) GTEST_SKIP() << disk.why() << " (docs/reliability.md: the manual test)";
  // Database and runs both on the small disk, as on a real full disk.
  const fs::path db = dir / "disk/full.db";
  pid_t pid = spawn(run_cmd(dir, db), dir / "log1");
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    Reader r(db);
    if (r.scalar("SELECT COUNT(*) FROM results").value_or(0) >= 3) break;
  }
  // Fill it up.
  {
    std::FILE* f = std::fopen((dir / "disk/filler").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::vector<char> block(4096, 'x');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {
    }
    std::fclose(f);
  }
  int rc = -1;
  for (int i = 0; i < 600; ++i) {
    if (auto e = poll_exit(pid)) {
      rc = *e;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (rc == -1) {
    ::kill(pid, SIGKILL);
    wait_exit(pid);
  }
  const std::string log = slurp(dir / "log1");
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(rc, -1) << "jamlab neither finished nor stopped on a full disk\n" << log;
  EXPECT_TRUE(log.find("No space left on device") != std::string::npos ||
              log.find("database or disk is full") != std::string::npos)
      << log;
  {
    Reader r(db);
    auto ok = r.rows("PRAGMA integrity_check");
    ASSERT_FALSE(ok.empty());
    EXPECT_EQ(ok[0], "ok");
  }
  fs::remove(dir / "disk/filler");  // space returns
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  rc = run(run_cmd(dir, db), dir / "log2");
  EXPECT_EQ(rc, 0) << slurp(dir / "log2");
  EXPECT_EQ(study_fingerprint(db), study_fingerprint(dir / "ref.db"));
  Reader r(db);
  std::printf(
      "[reliability] full disk: stopped with \"%s\"; resumed: %lld jobs done, %lld attempts "
      "failed on the full disk and retried\n",
      log.substr(log.rfind("error"), 160).c_str(),
      r.scalar("SELECT COUNT(*) FROM jobs WHERE state='done'").value_or(-1),
      r.scalar("SELECT COUNT(*) FROM attempts WHERE state='failed'").value_or(-1));
}

TEST(Reliability, NewerSchemaDatabaseIsRefusedByteForByte) {
  TempDir dir;
  std::ofstream(dir / "study.json") << kGrid;
  const fs::path db = dir / "new.db";
  {
    Db d(db);
    migrate(d);
    d.exec(
        "INSERT INTO schema_migrations(version, name, checksum) VALUES (999, '999_future.sql', "
        "'x')");
    d.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  ASSERT_FALSE(fs::exists(fs::path(db.string() + "-wal")));
  const std::string before = file_hash(db);
  for (const std::vector<std::string>& cmd :
       {run_cmd(dir, db), std::vector<std::string>{jamlab(), "status", "--db", db.string()},
        std::vector<std::string>{jamlab(), "report", "--db", db.string()}}) {
    int rc = run(cmd, dir / "log");
    EXPECT_NE(rc, 0) << cmd[1];
    EXPECT_EQ(file_hash(db), before) << cmd[1] << " modified the database";
  }
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("schema version 999, newer than this jamlab knows"), std::string::npos) << log;
}

TEST(Reliability, ChangedStudyUnderAnExistingDatabaseIsRefusedByteForByte) {
  TempDir dir;
  std::ofstream(dir / "study.json") << kGrid;
  fault_env("", "0.05");
  const fs::path db = dir / "s.db";
  ASSERT_EQ(run(run_cmd(dir, db), dir / "log1"), 0) << slurp(dir / "log1");
  {
    Db d(db);
    d.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  const std::string before = file_hash(db);
  std::string changed = kGrid;
  changed.replace(changed.find("0.66]"), 5, "0.67]");
  std::ofstream(dir / "study.json") << changed;
  int rc = run(run_cmd(dir, db), dir / "log2");
  EXPECT_EQ(rc, 3) << slurp(dir / "log2");
  EXPECT_NE(slurp(dir / "log2").find("--new-version"), std::string::npos) << slurp(dir / "log2");
  EXPECT_EQ(file_hash(db), before) << "a refused study modified the database";
}

}  // namespace
}  // namespace jamlab::orch::rel
