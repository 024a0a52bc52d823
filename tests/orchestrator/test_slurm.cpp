// Against a real single-node Slurm (tools/slurm/start-local, started by the slurm_cluster ctest
// fixture): submission as throttled arrays, every way an attempt ends (exit 3, scancel, the
// walltime warning with a resume from the checkpoint), an orchestrator killed and restarted
// while its jobs run, and the small study giving the same results as the local executor.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "db/db.hpp"
#include "exec/slurm_executor.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

namespace fs = std::filesystem;
using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;
using test::bin_dir;
using test::TempDir;
using Clock = std::chrono::steady_clock;

using test::slurp;

// Skips the test (with start-local's reason) unless the fixture's cluster is up.
#define REQUIRE_SLURM()                                                                         \
  do {                                                                                          \
    fs::path d = JAMLAB_SLURM_DIR;                                                              \
    if (fs::exists(d / "unavailable"))                                                          \
      GTEST_SKIP() << "Slurm unavailable: " << slurp(d / "unavailable");                        \
    if (!fs::exists(d / "ready"))                                                               \
      GTEST_SKIP() << "no test cluster in " << d                                                \
                   << ": run through ctest (fixture slurm_cluster) or tools/slurm/start-local"; \
    ::setenv("SLURM_CONF", (d / "slurm.conf").c_str(), 1);                                      \
  } while (0)

std::string sh(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ::pclose(p);
  return out;
}

std::string jamlab() {
  return (bin_dir() / "jamlab").string();
}

// A worker for the state tests, by protocol.phi: 0.63 unstable (exit 3); 0.67 runs until
// cancelled in its first attempt; 0.68 waits for the walltime warning, checkpoints and exits 5,
// and finishes at once when started from the checkpoint; others converge after a moment.
const char* kStateWorker = R"(#!/bin/bash
[ "$1" = validate ] && exit 0
job=$2; out=$4
phi=$(sed -n 's/.*"phi": *\([0-9.eE+-]*\).*/\1/p' "$job" | head -n 1)
result() { printf '{"status": "%s", "classification": "jammed", "phi": %s, "pressure": 1, "z": 6, "steps": %s}\n' "$1" "$phi" "$2" > "$out/result.json.tmp"; mv "$out/result.json.tmp" "$out/result.json"; }
case "$phi" in
  0.63) printf '{"status": "unstable", "message": "overlap"}\n' > "$out/result.json"; exit 3 ;;
  0.67) trap '' USR1; case "$out" in */attempt-1) sleep 300 ;; esac ;;
  0.68)
    if grep -q '"kind": "checkpoint"' "$job"; then
      grep -q 'checkpoint-yield.bin' "$job" || exit 4
      result converged 7; exit 0
    fi
    trap 'echo ckpt > "$out/checkpoint-yield.bin"; result yielded 5; exit 5' USR1
    for i in $(seq 300); do sleep 0.5; done
    exit 4 ;;
esac
sleep "${STATE_WORKER_SLEEP:-0.3}"
result converged 10
)";

fs::path write_worker(const TempDir& dir) {
  fs::path w = dir / "worker.sh";
  std::ofstream(w) << kStateWorker;
  fs::permissions(w, fs::perms::owner_all);
  return w;
}

fs::path write_study(const TempDir& dir, const std::string& name, const std::string& phis,
                     const std::string& slurm) {
  fs::path s = dir / (name + ".json");
  std::ofstream(s) << fmt::format(R"({{
  "name": "{}", "seed": 3,
  "base": {{"scene": {{"n": 64}}, "protocol": {{"rate": 0.01}}}},
  "execution": {{"max_attempts": 2, "timeout_s": 600, "slurm": {}}},
  "stages": [{{"name": "grid", "kind": "grid", "axes": {{"protocol.phi": [{}]}}}}]}})",
                                  name, slurm, phis);
  return s;
}

struct AttemptRow {
  double phi;
  int number;
  std::string state, reason, external_id, resume_from;
  std::optional<std::int64_t> array_index;
};

std::vector<AttemptRow> attempts(const fs::path& db_file) {
  Db db(db_file);
  Statement q(db,
              "SELECT json_extract(j.spec, '$.protocol.phi'), a.number, a.state, a.reason, "
              "a.external_id, a.resume_from, a.array_index FROM attempts a JOIN jobs j ON "
              "j.id=a.job_id ORDER BY 1, 2");
  std::vector<AttemptRow> out;
  while (q.step())
    out.push_back({q.real(0), static_cast<int>(q.int64(1)), q.text(2), q.opt_text(3).value_or(""),
                   q.opt_text(4).value_or(""), q.opt_text(5).value_or(""), q.opt_int64(6)});
  return out;
}

// While jamlab runs: the database may exist before its migrations are all applied (no
// attempts.array_index yet); that reads as "nothing yet".
std::vector<AttemptRow> polled_attempts(const fs::path& db_file) {
  try {
    return attempts(db_file);
  } catch (const std::exception&) {
    return {};
  }
}

std::string dump(const std::vector<AttemptRow>& rows) {
  std::string s;
  for (const auto& r : rows)
    s += fmt::format("phi {} #{} {} {} ext={} idx={} resume={}\n", r.phi, r.number, r.state,
                     r.reason, r.external_id, r.array_index ? std::to_string(*r.array_index) : "-",
                     r.resume_from);
  return s;
}

TEST(Slurm, SubmitsReadyJobsAsOneThrottledArray) {
  REQUIRE_SLURM();
  TempDir dir;
  SlurmExecutorOptions o;
  o.worker = write_worker(dir);
  o.script_dir = dir / "slurm";
  o.poll_s = 0.2;
  o.slurm.array_limit = 2;
  ::setenv("STATE_WORKER_SLEEP", "2", 1);
  SlurmExecutor exec(o, std::make_unique<ProcessRunner>());
  for (int i = 1; i <= 5; ++i) {
    LaunchRequest r;
    r.attempt_id = i;
    r.work_dir = dir / fmt::format("a{}", i);
    r.job_file = r.work_dir / "job.json";
    fs::create_directories(r.work_dir);
    std::ofstream(r.job_file) << R"({"protocol": {"phi": 0.6}})";
    exec.launch(r);
  }
  auto launched = exec.flush();
  ASSERT_EQ(launched.size(), 5u);
  ASSERT_EQ(exec.submissions.size(), 1u);  // one sbatch for all five
  std::string job =
      launched[0].second.external_id.substr(0, launched[0].second.external_id.find('_'));
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(launched[i].second.external_id, fmt::format("{}_{}", job, i));
  EXPECT_NE(sh("scontrol show job -o " + job).find("ArrayTaskThrottle=2"), std::string::npos);
  std::set<std::int64_t> done;
  int most_running = 0;
  auto deadline = Clock::now() + std::chrono::seconds(90);
  while (done.size() < 5 && Clock::now() < deadline) {
    std::string running = sh("squeue -h -t running -j " + job + " -o %i");
    most_running =
        std::max(most_running, static_cast<int>(std::count(running.begin(), running.end(), '\n')));
    for (const auto& c : exec.wait(std::chrono::milliseconds(200))) {
      EXPECT_EQ(c.batch_state, "COMPLETED") << c.message;
      EXPECT_EQ(c.exit_code, 0) << c.message;
      done.insert(c.attempt_id);
    }
  }
  ::unsetenv("STATE_WORKER_SLEEP");
  EXPECT_EQ(done.size(), 5u);
  EXPECT_LE(most_running, 2);  // the %2 throttle
  EXPECT_EQ(most_running, 2);  // and the node runs two at once
  for (int i = 1; i <= 5; ++i) EXPECT_TRUE(fs::exists(dir / fmt::format("a{}/result.json", i)));
}

// Exit 3 (unstable: failed, not retried), scancel (CANCELLED: failed with the state as the
// reason, retried and then done), plain success.
TEST(Slurm, TerminalStatesMapToAttemptStates) {
  REQUIRE_SLURM();
  TempDir dir;
  auto worker = write_worker(dir);
  auto study = write_study(dir, "states", "0.60, 0.63, 0.67", R"({"array_limit": 3})");
  fs::path db = dir / "s.db";
  pid_t pid = spawn({jamlab(), "run", study.string(), "--db", db.string(), "--executor", "slurm",
                     "--worker", worker.string(), "--slurm-poll", "0.3"},
                    dir / "log");
  ASSERT_GT(pid, 0);
  // Cancel phi 0.67's first attempt once it runs.
  bool cancelled = false;
  auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!cancelled && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (!fs::exists(db)) continue;
    for (const auto& a : polled_attempts(db)) {
      if (a.phi == 0.67 && a.number == 1 && !a.external_id.empty() &&
          sh("squeue -h -t running -j " + a.external_id + " -o %T").find("RUNNING") !=
              std::string::npos) {
        sh("scancel " + a.external_id);
        cancelled = true;
      }
    }
  }
  int rc = wait_exit(pid);
  ASSERT_TRUE(cancelled) << slurp(dir / "log");
  EXPECT_EQ(rc, 4) << slurp(dir / "log");  // finished, with the unstable job failed
  auto rows = attempts(db);
  ASSERT_EQ(rows.size(), 4u) << dump(rows);
  EXPECT_EQ(rows[0].state, "succeeded") << dump(rows);
  EXPECT_EQ(rows[1].state, "failed");
  EXPECT_EQ(rows[1].reason, "unstable");  // the worker contract's exit 3: not retried
  EXPECT_EQ(rows[2].state, "failed");
  EXPECT_EQ(rows[2].reason, "CANCELLED") << dump(rows);
  EXPECT_EQ(rows[3].state, "succeeded") << dump(rows);
  for (const auto& r : rows) {
    EXPECT_FALSE(r.external_id.empty()) << dump(rows);
  }
  // The first three went out together as an array.
  EXPECT_TRUE(rows[0].array_index && rows[1].array_index && rows[2].array_index) << dump(rows);
}

// --time-limit 1 minute with the warning 55 s before it: Slurm sends USR1 (within its 30 s
// time-limit check), the batch shell forwards it, the worker checkpoints and exits 5; the
// attempt is yielded, and the next one starts from checkpoint-yield.bin.
TEST(Slurm, WalltimeWarningYieldsAndResumesFromCheckpoint) {
  REQUIRE_SLURM();
  TempDir dir;
  auto worker = write_worker(dir);
  auto study = write_study(dir, "walltime", "0.68", R"({"time_limit": "1", "signal_lead_s": 55})");
  fs::path db = dir / "w.db";
  auto t0 = Clock::now();
  int rc = run({jamlab(), "run", study.string(), "--db", db.string(), "--executor", "slurm",
                "--worker", worker.string(), "--slurm-poll", "0.3"},
               dir / "log");
  double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(rc, 0) << slurp(dir / "log");
  auto rows = attempts(db);
  ASSERT_EQ(rows.size(), 2u) << dump(rows) << slurp(dir / "log");
  EXPECT_EQ(rows[0].state, "yielded") << dump(rows);
  EXPECT_EQ(rows[0].reason, "yielded");
  EXPECT_EQ(rows[1].state, "succeeded") << dump(rows);
  EXPECT_NE(rows[1].resume_from.find("attempt-1/checkpoint-yield.bin"), std::string::npos)
      << dump(rows);
  Db d(db);
  Statement q(d, "SELECT failures, state FROM jobs");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.int64(0), 0);  // a yield is not a failure
  std::cout << "walltime round trip: " << took << " s\n";
}

// Killed with SIGKILL while its array runs, restarted: it re-attaches to the recorded job ids,
// submits nothing twice, and ingests every result.
TEST(Slurm, KilledOrchestratorReattachesWithoutDuplicates) {
  REQUIRE_SLURM();
  TempDir dir;
  auto worker = write_worker(dir);
  auto study =
      write_study(dir, "restart", "0.60, 0.61, 0.62, 0.64, 0.65, 0.66", R"({"array_limit": 2})");
  fs::path db = dir / "r.db";
  ::setenv("STATE_WORKER_SLEEP", "2", 1);
  std::vector<std::string> cmd = {jamlab(),        "run",          study.string(), "--db",
                                  db.string(),     "--executor",   "slurm",        "--worker",
                                  worker.string(), "--slurm-poll", "0.3"};
  pid_t pid = spawn(cmd, dir / "log1");
  ASSERT_GT(pid, 0);
  bool killed = false;
  auto deadline = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!fs::exists(db)) continue;
    auto rows = polled_attempts(db);
    int submitted = 0, ended = 0;
    for (const auto& r : rows) {
      submitted += !r.external_id.empty();
      ended += r.state != "running";
    }
    if (rows.size() == 6 && submitted == 6 && ended >= 1 && ended < 6) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
  }
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_TRUE(killed) << slurp(dir / "log1");
  int rc = run(cmd, dir / "log2");
  ::unsetenv("STATE_WORKER_SLEEP");
  EXPECT_EQ(rc, 0) << slurp(dir / "log2");
  auto rows = attempts(db);
  EXPECT_EQ(rows.size(), 6u) << dump(rows);  // one attempt per job: nothing submitted twice
  std::set<std::string> arrays;
  for (const auto& r : rows) {
    EXPECT_EQ(r.state, "succeeded") << dump(rows);
    arrays.insert(r.external_id.substr(0, r.external_id.find('_')));
  }
  EXPECT_EQ(arrays.size(), 1u) << dump(rows);  // all six in the first session's one array
  Db d(db);
  Statement q(d,
              "SELECT (SELECT COUNT(*) FROM results), (SELECT COUNT(*) FROM events WHERE "
              "kind='attempt.reattached')");
  q.step();
  EXPECT_EQ(q.int64(0), 6);
  EXPECT_GE(q.int64(1), 1);
  EXPECT_NE(slurp(dir / "log2").find("re-attached"), std::string::npos) << slurp(dir / "log2");
}

// sbatch refuses a partition that does not exist: jamlab stops (exit 1) instead of failing
// the jobs, and the next run re-queues those attempts without counting them.
TEST(Slurm, RefusedSubmissionStopsWithoutUsingUpAttempts) {
  REQUIRE_SLURM();
  TempDir dir;
  auto worker = write_worker(dir);
  auto study = write_study(dir, "refused", "0.60, 0.61", "{}");
  fs::path db = dir / "p.db";
  std::vector<std::string> cmd = {jamlab(),        "run",          study.string(), "--db",
                                  db.string(),     "--executor",   "slurm",        "--worker",
                                  worker.string(), "--slurm-poll", "0.3"};
  auto bad = cmd;
  bad.push_back("--partition=nosuch");
  EXPECT_EQ(run(bad, dir / "log1"), 1) << slurp(dir / "log1");
  EXPECT_NE(slurp(dir / "log1").find("invalid partition"), std::string::npos)
      << slurp(dir / "log1");
  EXPECT_EQ(run(cmd, dir / "log2"), 0) << slurp(dir / "log2");
  auto rows = attempts(db);
  ASSERT_EQ(rows.size(), 4u) << dump(rows);
  for (const auto& r : rows) EXPECT_EQ(r.state, r.number == 1 ? "lost" : "succeeded") << dump(rows);
  Db d(db);
  Statement q(d, "SELECT SUM(failures), SUM(state='done') FROM jobs");
  q.step();
  EXPECT_EQ(q.int64(0), 0);
  EXPECT_EQ(q.int64(1), 2);
}

// slurmd killed under a running job: after SlurmdTimeout (30 s in start-local's slurm.conf)
// the job ends NODE_FAIL, which is a failure named by the state and retried; the test starts
// slurmd again (and puts its PID in place of the old one, for stop-local) so the retry runs.
TEST(Slurm, NodeFailureIsRetried) {
  REQUIRE_SLURM();
  fs::path cluster = JAMLAB_SLURM_DIR;
  TempDir dir;
  auto worker = write_worker(dir);
  auto study = write_study(dir, "nodefail", "0.67", "{}");
  fs::path db = dir / "n.db";
  pid_t pid = spawn({jamlab(), "run", study.string(), "--db", db.string(), "--executor", "slurm",
                     "--worker", worker.string(), "--slurm-poll", "0.5"},
                    dir / "log");
  ASSERT_GT(pid, 0);
  bool running = false;
  auto deadline = Clock::now() + std::chrono::seconds(30);
  while (!running && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (!fs::exists(db)) continue;
    for (const auto& a : polled_attempts(db))
      running |= !a.external_id.empty() &&
                 sh("squeue -h -t running -j " + a.external_id + " -o %T").find("RUNNING") !=
                     std::string::npos;
  }
  ASSERT_TRUE(running) << slurp(dir / "log");
  // Replace slurmd: SIGKILL the one start-local recorded, start another, record that one.
  std::string pids = slurp(cluster / "pids"), kept;
  pid_t old_slurmd = 0;
  std::stringstream lines(pids);
  for (std::string name, p; lines >> name >> p;) {
    if (name == "slurmd")
      old_slurmd = std::stoi(p);
    else
      kept += name + " " + p + "\n";
  }
  ASSERT_GT(old_slurmd, 0) << pids;
  ::kill(old_slurmd, SIGKILL);
  // Long enough for slurmctld to declare the node dead (SlurmdTimeout=30).
  deadline = Clock::now() + std::chrono::seconds(90);
  bool node_failed = false;
  while (!node_failed && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    for (const auto& a : polled_attempts(db)) node_failed |= a.reason == "NODE_FAIL";
  }
  pid_t slurmd = spawn({"/usr/sbin/slurmd", "-D", "-f", (cluster / "slurm.conf").string()},
                       cluster / "slurmd-restarted.out");
  ASSERT_GT(slurmd, 0);
  std::ofstream(cluster / "pids") << kept << "slurmd " << slurmd << "\n";
  EXPECT_TRUE(node_failed) << dump(attempts(db)) << slurp(dir / "log");
  EXPECT_EQ(wait_exit(pid), 0) << slurp(dir / "log");
  auto rows = attempts(db);
  ASSERT_EQ(rows.size(), 2u) << dump(rows);
  EXPECT_EQ(rows[0].state, "failed");
  EXPECT_EQ(rows[0].reason, "NODE_FAIL");
  EXPECT_EQ(rows[1].state, "succeeded") << dump(rows);
}

// The real worker: USR1 through the batch shell (as the walltime warning would send it, here
// with scancel --batch --signal so that it comes mid-compression), a checkpoint, exit 5, and a
// second attempt from checkpoint-yield.bin that ends bit for bit where the local, uninterrupted
// run ends, its steps adding up to the uninterrupted count.
TEST(Slurm, RealWorkerYieldsAndResumesExactly) {
  REQUIRE_SLURM();
  fs::path worker = bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " does not exist (build jamlab-worker)";
  TempDir dir;
  fs::path study = dir / "resume.json";
  std::ofstream(study) << R"({"name": "resume", "seed": 5,
    "base": {"scene": {"n": 64, "material": "silicone_droplets", "force_law": "emulsion_linear",
                       "friction": 0},
             "protocol": {"rate": 0.0002}},
    "execution": {"max_attempts": 1},
    "stages": [{"name": "one", "kind": "grid", "axes": {"protocol.phi": [0.66]}}]})";
  ASSERT_EQ(run({jamlab(), "run", study.string(), "--db", (dir / "local.db").string()},
                dir / "local.log"),
            0)
      << slurp(dir / "local.log");
  fs::path db = dir / "slurm.db";
  pid_t pid = spawn({jamlab(), "run", study.string(), "--db", db.string(), "--executor", "slurm",
                     "--slurm-poll", "0.3"},
                    dir / "slurm.log");
  ASSERT_GT(pid, 0);
  bool signalled = false;
  auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!signalled && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!fs::exists(db)) continue;
    for (const auto& a : polled_attempts(db)) {
      // thermo.csv exists once the worker runs its job, after it set up its USR1 handler.
      Db d(db);
      Statement w(d, "SELECT work_dir FROM attempts WHERE number=1");
      if (a.number != 1 || a.external_id.empty() || !w.step() ||
          !fs::exists(fs::path(w.text(0)) / "thermo.csv"))
        continue;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      sh("scancel --batch --signal=USR1 " + a.external_id);
      signalled = true;
    }
  }
  int rc = wait_exit(pid);
  ASSERT_TRUE(signalled) << slurp(dir / "slurm.log");
  ASSERT_EQ(rc, 0) << slurp(dir / "slurm.log");
  auto rows = attempts(db);
  ASSERT_EQ(rows.size(), 2u) << dump(rows) << slurp(dir / "slurm.log");
  EXPECT_EQ(rows[0].state, "yielded") << dump(rows);
  EXPECT_EQ(rows[1].state, "succeeded") << dump(rows);
  EXPECT_NE(rows[1].resume_from.find("attempt-1/checkpoint-yield.bin"), std::string::npos);
  auto one = [](const fs::path& f, const std::string& sql) {
    Db d(f);
    Statement q(d, sql);
    q.step();
    return q.text(0);
  };
  const std::string final_state =
      "SELECT printf('%.17g %.17g %.17g %s', phi, pressure, z, "
      "classification) FROM results";
  EXPECT_EQ(one(db, final_state), one(dir / "local.db", final_state));
  Db d(db);
  Statement w(d, "SELECT work_dir FROM attempts WHERE number=1");
  ASSERT_TRUE(w.step());
  auto yielded = nlohmann::json::parse(slurp(fs::path(w.text(0)) / "result.json"));
  EXPECT_EQ(yielded["status"], "yielded");
  std::int64_t first = yielded["steps"].get<std::int64_t>();
  std::int64_t rest = std::stoll(one(db, "SELECT steps FROM results"));
  EXPECT_GT(first, 0);
  EXPECT_EQ(first + rest, std::stoll(one(dir / "local.db", "SELECT steps FROM results")));
  std::cout << fmt::format("yielded after {} steps, resumed for {} more\n", first, rest);
}

std::string fingerprint(const fs::path& file) {
  Db db(file);
  std::string out;
  auto add = [&](const std::string& sql) {
    Statement q(db, sql);
    while (q.step()) {
      for (int i = 0; i < q.columns(); ++i) out += q.text(i) + "|";
      out += "\n";
    }
  };
  add("SELECT json_remove(j.spec, '$.protocol.start.path') AS s, j.state, r.status,"
      " r.classification, r.phi, r.pressure, r.z, r.steps"
      " FROM jobs j LEFT JOIN results r ON r.job_id=j.id ORDER BY s");
  add("SELECT h.hash, b.status, b.lo, b.hi, b.phi_c, b.probes FROM bisections b"
      " JOIN histories h ON h.id=b.history_id ORDER BY h.hash");
  return out;
}

TEST(Slurm, SmallStudyEqualsLocalExecutor) {
  REQUIRE_SLURM();
  fs::path worker = bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " does not exist (build jamlab-worker)";
  TempDir dir;
  std::string study = (test::source_dir() / "studies/slurm_smoke.json").string();
  auto t0 = Clock::now();
  ASSERT_EQ(run({jamlab(), "run", study, "--db", (dir / "local.db").string(), "--jobs", "2"},
                dir / "local.log"),
            0)
      << slurp(dir / "local.log");
  auto t1 = Clock::now();
  ASSERT_EQ(run({jamlab(), "run", study, "--db", (dir / "slurm.db").string(), "--executor", "slurm",
                 "--slurm-poll", "0.3"},
                dir / "slurm.log"),
            0)
      << slurp(dir / "slurm.log");
  auto t2 = Clock::now();
  std::string local = fingerprint(dir / "local.db");
  EXPECT_FALSE(local.empty());
  EXPECT_EQ(fingerprint(dir / "slurm.db"), local);
  Db d(dir / "slurm.db");
  Statement q(d,
              "SELECT COUNT(*), COUNT(DISTINCT substr(external_id, 1, instr(external_id || '_', "
              "'_') - 1)), MAX(array_index) + 1 FROM attempts WHERE executor='slurm'");
  q.step();
  std::cout << fmt::format(
      "local {:.1f} s, slurm {:.1f} s: {} attempts in {} submissions, "
      "largest array {}\n",
      std::chrono::duration<double>(t1 - t0).count(),
      std::chrono::duration<double>(t2 - t1).count(), q.int64(0), q.int64(1),
      q.opt_int64(2).value_or(1));
}

}  // namespace
}  // namespace jamlab::orch
