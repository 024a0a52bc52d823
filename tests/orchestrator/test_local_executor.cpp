// The local executor with real child processes, using fake_worker.sh in place of
// jamlab-worker, and `jamlab run` killed with SIGKILL and resumed with that worker.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "db/db.hpp"
#include "exec/local_executor.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

using test::TempDir;
namespace fs = std::filesystem;
using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;

fs::path fake_worker() {
  return test::source_dir() / "tests/orchestrator/fake_worker.sh";
}

LaunchRequest request(const TempDir& dir, std::int64_t id, double phi, double timeout = 0) {
  LaunchRequest r;
  r.attempt_id = id;
  r.work_dir = dir / ("a" + std::to_string(id));
  fs::create_directories(r.work_dir);
  r.job_file = r.work_dir / "job.json";
  std::ofstream(r.job_file) << nlohmann::json{{"protocol", {{"phi", phi}}}}.dump(1);
  r.timeout_s = timeout;
  return r;
}

std::vector<Completion> wait_all(LocalExecutor& e, double seconds = 20) {
  return test::wait_all(e, seconds);
}

TEST(LocalExecutor, RunsWorkersAndReportsExitCodes) {
  TempDir dir;
  LocalExecutor e(fake_worker());
  auto info = e.launch(request(dir, 1, 0.65));
  e.launch(request(dir, 2, 0.66));
  ASSERT_TRUE(info.pid);
  EXPECT_EQ(e.running(), 2);
  auto done = wait_all(e);
  ASSERT_EQ(done.size(), 2u);
  for (const auto& c : done) {
    if (c.attempt_id == 1) {
      EXPECT_EQ(c.exit_code, 0);
    }
    if (c.attempt_id == 2) {
      EXPECT_EQ(c.exit_code, 4);
    }
  }
  EXPECT_TRUE(fs::exists(dir / "a1/result.json"));
  EXPECT_NE(std::ifstream(dir / "a2/worker.err").peek(), EOF);
}

TEST(LocalExecutor, TimeoutKillsTheWorkerWhenItsTimeHasComeAndNotBefore) {
  TempDir dir;
  test::ManualClock clock;
  LocalExecutor e(fake_worker(), false, clock);
  auto info = e.launch(request(dir, 1, 0.67, 5.0));  // a worker that never ends by itself
  ASSERT_TRUE(test::eventually([&] { return process_alive(*info.pid, (dir / "a1").string()); }));
  clock.advance(4.9);
  EXPECT_TRUE(e.wait(std::chrono::milliseconds(0)).empty());
  EXPECT_TRUE(process_alive(*info.pid, ""));
  clock.advance(0.2);
  auto done = e.wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(done[0].timed_out);
  EXPECT_NE(done[0].message.find("timeout 5 s"), std::string::npos) << done[0].message;
  EXPECT_FALSE(process_alive(*info.pid, ""));
}

TEST(LocalExecutor, AHungWorkerIsKilledAfterHangSWithoutProgress) {
  TempDir dir;
  test::ManualClock clock;
  LocalExecutor e(fake_worker(), false, clock);
  auto r = request(dir, 1, 0.67);
  r.hang_s = 60;
  auto info = e.launch(r);
  ASSERT_TRUE(test::eventually([&] { return process_alive(*info.pid, (dir / "a1").string()); }));
  clock.advance(59);
  EXPECT_TRUE(e.wait(std::chrono::milliseconds(0)).empty());
  clock.advance(2);
  auto done = e.wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_NE(done[0].message.find("hung: no progress"), std::string::npos) << done[0].message;
  EXPECT_FALSE(process_alive(*info.pid, ""));
}

TEST(LocalExecutor, CancelStopsTheWorker) {
  TempDir dir;
  LocalExecutor e(fake_worker());
  auto info = e.launch(request(dir, 1, 0.67));
  // Once the worker has exec'd, its command line names its directory.
  ASSERT_TRUE(test::eventually([&] { return process_alive(*info.pid, (dir / "a1").string()); }));
  e.cancel(1);
  EXPECT_EQ(e.running(), 0);
  EXPECT_FALSE(process_alive(*info.pid, ""));
}

TEST(LocalExecutor, ReattachAdoptsALiveWorkerOnly) {
  TempDir dir;
  LocalExecutor first(fake_worker());
  auto info = first.launch(request(dir, 1, 0.65));
  ASSERT_TRUE(test::eventually([&] { return process_alive(*info.pid, (dir / "a1").string()); }));
  AttemptRecord rec;
  rec.attempt_id = 1;
  rec.host = host_name();
  rec.pid = info.pid;
  rec.work_dir = dir / "a1";
  LocalExecutor second(fake_worker());
  EXPECT_EQ(second.reattach(rec), Reattach::adopted);
  auto done = wait_all(second);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0].exit_code);  // not our child: status unknown
  EXPECT_TRUE(fs::exists(dir / "a1/result.json"));
  first.cancel(1);  // reaps the zombie
  EXPECT_EQ(second.reattach(rec), Reattach::gone);
  rec.pid = ::getpid();  // alive, but not that attempt's process
  EXPECT_EQ(second.reattach(rec), Reattach::gone);
  rec.host = "elsewhere";
  EXPECT_EQ(second.reattach(rec), Reattach::gone);
}

using test::slurp;

// `jamlab run` with the script worker, SIGKILLed twice mid-run: the third run finishes the
// study with every job run to completion exactly as often as needed and nothing duplicated.
TEST(LocalExecutor, JamlabSurvivesSigkill) {
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({
    "name": "kill", "seed": 5, "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [
      {"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.60, 0.61, 0.62, 0.63, 0.645, 0.65]}},
      {"name": "b", "kind": "bisection", "lo": 0.6, "hi": 0.7, "tolerance": 0.02}
    ]})";
  std::string jamlab = (test::bin_dir() / "jamlab").string();
  std::vector<std::string> cmd = {
      jamlab, "run",      (dir / "study.json").string(), "--db", (dir / "k.db").string(), "--jobs",
      "2",    "--worker", fake_worker().string()};
  ::setenv("FAKE_WORKER_SLEEP", "0.3", 1);
  for (int threshold : {2, 6}) {
    pid_t pid = spawn(cmd, dir / "log");
    ASSERT_GT(pid, 0);
    // Kill it wherever it is once that many results are in.
    for (int i = 0; i < 300; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!fs::exists(dir / "k.db")) continue;
      Db reader(dir / "k.db");
      Statement has(reader, "SELECT 1 FROM sqlite_master WHERE name='results'");
      if (!has.step()) continue;
      Statement n(reader, "SELECT COUNT(*) FROM results");
      n.step();
      if (n.int64(0) >= threshold) break;
    }
    ::kill(pid, SIGKILL);
    EXPECT_EQ(wait_exit(pid), 128 + SIGKILL) << slurp(dir / "log");
  }
  int rc = wait_exit(spawn(cmd, dir / "log"));
  ASSERT_EQ(rc, 0) << slurp(dir / "log");
  Db db(dir / "k.db");
  auto scalar = [&](const std::string& sql) {
    Statement q(db, sql);
    q.step();
    return q.int64(0);
  };
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM jobs WHERE state != 'done'"), 0);
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), scalar("SELECT COUNT(*) FROM jobs"));
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts WHERE state='running'"), 0);
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM sessions WHERE end_reason='died'"), 2);
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts WHERE state='succeeded'"),
            scalar("SELECT COUNT(*) FROM jobs"));
  Statement b(db, "SELECT status, lo, hi FROM bisections");
  ASSERT_TRUE(b.step());
  EXPECT_EQ(b.text(0), "converged");
  EXPECT_LE(b.real(1), 0.64);
  EXPECT_GE(b.real(2), 0.64);
}

TEST(LocalExecutor, WorkerRejectsBadJobsBeforeAnythingRuns) {
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({
    "name": "pre", "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [{"name": "g", "kind": "grid",
                "axes": {"scene.force_law": ["hertz_mindlin", "bogus"], "protocol.phi": [0.6]}}]})";
  std::vector<std::string> cmd = {(test::bin_dir() / "jamlab").string(),
                                  "run",
                                  (dir / "study.json").string(),
                                  "--db",
                                  (dir / "p.db").string(),
                                  "--worker",
                                  fake_worker().string()};
  EXPECT_EQ(wait_exit(spawn(cmd, dir / "log")), 2);
  std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("stages[0] (g), combination 1"), std::string::npos) << log;
  EXPECT_NE(log.find("scene.force_law: \"bogus\""), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "p.db"));
  EXPECT_FALSE(fs::exists(dir / "p-runs"));
}

TEST(LocalExecutor, CtrlCStopsWorkersAndResumes) {
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({
    "name": "int", "seed": 5, "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [{"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.60, 0.61, 0.62, 0.63]}}]})";
  std::string jamlab = (test::bin_dir() / "jamlab").string();
  std::vector<std::string> cmd = {
      jamlab, "run",      (dir / "study.json").string(), "--db", (dir / "i.db").string(), "--jobs",
      "2",    "--worker", fake_worker().string()};
  ::setenv("FAKE_WORKER_SLEEP", "1", 1);
  pid_t pid = spawn(cmd, dir / "log");
  // Both workers running and exec'd: then the interrupt has two workers to ask.
  ASSERT_TRUE(test::eventually([&] {
    try {
      if (!fs::exists(dir / "i.db")) return false;
      Db db(dir / "i.db");
      Statement q(db, "SELECT pid, work_dir FROM attempts WHERE state = 'running'");
      int alive = 0;
      while (q.step()) alive += !q.is_null(0) && worker_alive(q.int64(0), q.text(1));
      return alive == 2;
    } catch (const std::exception&) {
      return false;  // the schema is still being created
    }
  })) << slurp(dir / "log");
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << slurp(dir / "log");
  {
    // The two running workers were asked to checkpoint and stop, and did.
    Db db(dir / "i.db");
    Statement q(db, "SELECT COUNT(*) FROM attempts WHERE state='yielded'");
    q.step();
    EXPECT_EQ(q.int64(0), 2) << slurp(dir / "log");
  }
  ::setenv("FAKE_WORKER_SLEEP", "0.1", 1);
  EXPECT_EQ(wait_exit(spawn(cmd, dir / "log")), 0) << slurp(dir / "log");
}

}  // namespace
}  // namespace jamlab::orch
