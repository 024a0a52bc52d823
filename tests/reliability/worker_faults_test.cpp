// Faulty workers under a real `jamlab run`: killed mid-run, hung (no heartbeat progress),
// exiting non-zero, writing a truncated, corrupt or out-of-range result.json. Each is detected,
// recorded with its reason, retried within max_attempts, and no bad file is ever ingested.
// Also: hang detection itself at the executor level, and the real worker's heartbeat.
#include <gtest/gtest.h>

#include <thread>

#include "exec/attempt_verdict.hpp"
#include "exec/local_executor.hpp"
#include "reliability_support.hpp"

namespace jamlab::orch::rel {
namespace {

LaunchRequest request(const TempDir& dir, std::int64_t id, double phi, double hang_s) {
  LaunchRequest r;
  r.attempt_id = id;
  r.work_dir = dir / ("j" + std::to_string(id)) / "attempt-1";
  fs::create_directories(r.work_dir);
  r.job_file = r.work_dir / "job.json";
  std::ofstream(r.job_file) << nlohmann::json{{"protocol", {{"phi", phi}}}}.dump(1);
  r.hang_s = hang_s;
  return r;
}

std::vector<Completion> wait_all(LocalExecutor& e, double seconds) {
  std::vector<Completion> all;
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (e.running() > 0 && std::chrono::steady_clock::now() < until)
    for (auto& c : e.wait(std::chrono::milliseconds(50))) all.push_back(c);
  return all;
}

TEST(Reliability, HungWorkerIsKilledAndASlowOneIsNot) {
  TempDir dir;
  fault_env("0.61:1:hang", "2.0");  // the other beats every 0.05 s for 2 s: slow, not hung
  LocalExecutor e(fault_worker());
  auto hung = e.launch(request(dir, 1, 0.61, 0.8));
  e.launch(request(dir, 2, 0.65, 0.8));
  auto done = wait_all(e, 30);
  fault_env("", "");
  ASSERT_EQ(done.size(), 2u);
  for (const auto& c : done) {
    if (c.attempt_id == 1) {
      EXPECT_TRUE(c.hung);
      EXPECT_EQ(c.message.rfind("hung: no progress for", 0), 0u) << c.message;
      EXPECT_NE(c.message.find("beat 0 step 0"), std::string::npos) << c.message;
    } else {
      EXPECT_FALSE(c.hung) << c.message;
      EXPECT_EQ(c.exit_code, 0);
    }
  }
  EXPECT_FALSE(process_alive(*hung.pid, ""));
  Verdict v = judge_attempt(done[0].hung ? done[0] : done[1], ResultProblem{"missing"});
  EXPECT_EQ(v.reason, "hung");
  EXPECT_TRUE(v.counts);
  EXPECT_FALSE(v.permanent);
}

// jamlab killed after launching a worker but before recording its pid leaves an attempt with
// neither host nor pid: the next jamlab finds the worker by its attempt directory instead of
// running the job a second time beside it.
TEST(Reliability, WorkerWithoutARecordedPidIsFoundAndAdopted) {
  TempDir dir;
  fault_env("", "1.0");
  LocalExecutor first(fault_worker());
  auto r = request(dir, 1, 0.65, 0);
  first.launch(r);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // until it has exec'd
  AttemptRecord rec;
  rec.attempt_id = 1;
  rec.work_dir = r.work_dir;  // host "" and no pid: never recorded
  LocalExecutor second(fault_worker());
  EXPECT_EQ(second.reattach(rec), Reattach::adopted);
  auto done = wait_all(second, 30);
  fault_env("", "");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_TRUE(fs::exists(r.work_dir / "result.json"));
  first.cancel(1);  // reaps it
  EXPECT_EQ(second.reattach(rec), Reattach::gone);
  AttemptRecord other = rec;
  other.work_dir = dir / "elsewhere/attempt-1";
  EXPECT_EQ(second.reattach(other), Reattach::gone);
}

TEST(Reliability, RealWorkerWritesItsHeartbeat) {
  fs::path worker = test::bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " is not built";
  TempDir dir;
  std::ofstream(dir / "job.json") << R"({"scene": {"material": "silicone_droplets",
    "force_law": "emulsion_linear", "friction": 0, "n": 32, "seed": 2},
    "protocol": {"phi": 0.5, "rate": 0.05, "relax": {"window": 200, "max_steps": 2000}}})";
  ::setenv("JAMLAB_HEARTBEAT_S", "0.001", 1);
  int rc =
      run({worker.string(), "run", (dir / "job.json").string(), "--out", (dir / "out").string()},
          dir / "log");
  ::unsetenv("JAMLAB_HEARTBEAT_S");
  ASSERT_EQ(rc, 0) << slurp(dir / "log");
  std::string beat = slurp(dir / "out/heartbeat");
  EXPECT_EQ(beat.rfind("beat ", 0), 0u) << beat;
  EXPECT_NE(beat.find("phase measure"), std::string::npos) << beat;
  EXPECT_FALSE(fs::exists(dir / "out/heartbeat.tmp"));
}

// One grid point per fault, each failing its first attempt; 0.69 hangs every time and fails
// after max_attempts. phi values are written as the job files spell them.
struct Fault {
  const char* phi;
  const char* mode;
  const char* reason;   // the attempt's recorded reason
  const char* message;  // a part of the recorded message
};
const Fault kFaults[] = {
    {"0.6", "hang", "hung", "hung: no progress for"},
    {"0.61", "selfkill", "crashed", "killed by signal 9"},
    {"0.62", "exit4", "internal_error", "exit code 4"},
    {"0.63", "exit1", "crashed", "exit code 1"},
    {"0.65", "truncated", "corrupt_result", "does not parse"},
    {"0.66", "corrupt", "corrupt_result", "does not parse"},
    {"0.67", "inf", "corrupt_result", "number overflow"},
    {"0.68", "nan", "corrupt_result", "does not parse"},
};

TEST(Reliability, FaultyWorkersAreDetectedRecordedAndRetried) {
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({
    "name": "faults", "seed": 1, "base": {"scene": {"n": 10}, "protocol": {"rate": 0.01}},
    "execution": {"max_attempts": 2, "timeout_s": 120, "hang_s": 1.5},
    "stages": [{"name": "g", "kind": "grid", "axes": {"protocol.phi":
      [0.60, 0.61, 0.62, 0.63, 0.64, 0.65, 0.66, 0.67, 0.68, 0.69]}}]})";
  std::string plan = "0.69:*:hang";
  for (const auto& f : kFaults) plan += std::string(" ") + f.phi + ":1:" + f.mode;
  fault_env(plan, "0.2", (dir / "ledger").string());
  const fs::path db = dir / "f.db";
  int rc = run({jamlab(), "run", (dir / "study.json").string(), "--db", db.string(), "--jobs", "2",
                "--worker", fault_worker().string()},
               dir / "log");
  fault_env("", "");
  EXPECT_EQ(rc, 4) << "finished with one failed job\n" << slurp(dir / "log");
  Reader r(db);
  auto one = [&](const std::string& sql) {
    auto rows = r.rows(sql);
    return rows.empty() ? std::string("<none>") : rows[0];
  };
  int detected = 0;
  for (const auto& f : kFaults) {
    SCOPED_TRACE(f.mode);
    const std::string job = "json_extract(j.spec, '$.protocol.phi')=" + std::string(f.phi);
    std::string a1 =
        one("SELECT a.state || '|' || a.reason || '|' || a.message FROM attempts a JOIN jobs j ON "
            "j.id=a.job_id WHERE a.number=1 AND " +
            job);
    EXPECT_EQ(a1.rfind(std::string("failed|") + f.reason + "|", 0), 0u) << a1;
    EXPECT_NE(a1.find(f.message), std::string::npos) << a1;
    if (a1.rfind(std::string("failed|") + f.reason, 0) == 0) ++detected;
    // Retried within the limit, and only the good file ingested.
    EXPECT_EQ(one("SELECT j.state || '|' || j.attempts || '|' || a.number FROM jobs j JOIN "
                  "results res ON res.job_id=j.id JOIN attempts a ON a.id=res.attempt_id WHERE " +
                  job),
              "done|2|2");
  }
  EXPECT_EQ(one("SELECT j.state || '|' || j.attempts || '|' || j.failure_reason FROM jobs j WHERE "
                "json_extract(j.spec, '$.protocol.phi')=0.69")
                .rfind("failed|2|hung: hung: no progress for", 0),
            0u);
  EXPECT_EQ(r.scalar("SELECT COUNT(*) FROM results r JOIN jobs j ON j.id=r.job_id WHERE "
                     "json_extract(j.spec, '$.protocol.phi')=0.69"),
            0);
  EXPECT_EQ(r.scalar("SELECT COUNT(*) FROM jobs WHERE state='done'"), 9);
  auto bad = non_finite_values(db);
  EXPECT_TRUE(bad.empty()) << join(bad);
  std::printf(
      "[reliability] worker faults injected: %zu kinds + a permanent hang (hang x3, selfkill, "
      "exit 4, exit 1, truncated, corrupt, 1e999, NaN): %d detected with the right reason, "
      "retried; %lld results ingested, none from a faulty attempt\n",
      std::size(kFaults), detected, r.scalar("SELECT COUNT(*) FROM results").value_or(-1));
}

}  // namespace
}  // namespace jamlab::orch::rel
