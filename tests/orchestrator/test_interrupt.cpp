// Ctrl-C, SIGTERM and SIGHUP keep the work in flight: the workers checkpoint and stop, their
// attempts end yielded, and the next run resumes them and ends bit for bit where a run never
// interrupted ends. A second signal stops the workers at once. Either way no worker is left.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "db/db.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;
using test::slurp;
using test::TempDir;
namespace fs = std::filesystem;

std::string jamlab() {
  return (test::bin_dir() / "jamlab").string();
}

// One slow compression: seconds of work to interrupt while it compresses.
const char* kOneJob = R"({
  "name": "one", "seed": 4,
  "base": {"scene": {"n": 400, "material": "silicone_droplets", "seed": 8},
           "protocol": {"rate": 0.0002, "relax": {"window": 2000, "max_steps": 20000}}},
  "stages": [{"name": "grid", "kind": "grid", "axes": {"protocol.phi": [0.62]}}]
})";

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0;
}

struct Attempt {
  std::string state, work_dir, resume_from;
  std::int64_t pid = 0;
};

std::vector<Attempt> attempts(const fs::path& db) {
  Db d(db);
  std::vector<Attempt> out;
  Statement q(d,
              "SELECT state, work_dir, COALESCE(resume_from, ''), COALESCE(pid, 0) FROM"
              " attempts ORDER BY id");
  while (q.step()) out.push_back({q.text(0), q.text(1), q.text(2), q.int64(3)});
  return out;
}

// Starts the study and waits until its worker has stepped for a while; returns jamlab's pid.
// It watches the attempt's heartbeat file, not the database: a reader opening the database
// while jamlab creates it can make jamlab's own open fail as "database is locked".
pid_t start_and_wait_for_steps(const fs::path& study, const fs::path& db, const fs::path& log) {
  const pid_t pid = spawn({jamlab(), "run", study.string(), "--db", db.string()}, log);
  const fs::path runs = db.parent_path() / (db.stem().string() + "-runs");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(runs, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->path().filename() != "heartbeat") continue;
      // Mid-compression ("beat K step S phi X phase P"): a checkpoint there resumes bit for
      // bit; one taken while relaxing restarts the relaxation's pressure window.
      const std::string beat = slurp(it->path());
      const auto at = beat.find(" step "), ph = beat.find(" phi ");
      try {
        if (at != std::string::npos && ph != std::string::npos &&
            std::stoll(beat.substr(at + 6)) > 2000 && std::stod(beat.substr(ph + 5)) < 0.45)
          return pid;
      } catch (const std::exception&) {  // the heartbeat being rewritten
      }
    }
  }
  return pid;
}

TEST(Interrupt, EachSignalYieldsTheWorkersAndTheNextRunResumesBitForBit) {
  if (!fs::exists(test::bin_dir() / "jamlab-worker")) GTEST_SKIP() << "needs jamlab-worker";
  TempDir dir;
  std::ofstream(dir / "one.json") << kOneJob;
  ASSERT_EQ(run({jamlab(), "run", (dir / "one.json").string(), "--db", (dir / "whole.db").string()},
                dir / "whole.log"),
            0)
      << slurp(dir / "whole.log");
  const std::string expected =
      slurp(fs::path(attempts(dir / "whole.db").back().work_dir) / "final.extxyz");
  ASSERT_FALSE(expected.empty());
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path db = dir / (std::to_string(sig) + ".db");
    const fs::path log = dir / (std::to_string(sig) + ".log");
    const pid_t pid = start_and_wait_for_steps(dir / "one.json", db, log);
    ASSERT_GT(pid, 0);
    ::kill(pid, sig);
    EXPECT_EQ(wait_exit(pid), 130) << "signal " << sig << "\n" << slurp(log);
    auto a = attempts(db);
    ASSERT_EQ(a.size(), 1u) << slurp(log);
    EXPECT_EQ(a[0].state, "yielded") << "signal " << sig << "\n" << slurp(log);
    EXPECT_TRUE(fs::exists(fs::path(a[0].work_dir) / "checkpoint-yield.bin"));
    EXPECT_FALSE(alive(static_cast<pid_t>(a[0].pid))) << "a worker was left running";
    EXPECT_NE(slurp(log).find("asked to checkpoint and stop"), std::string::npos) << slurp(log);
    ASSERT_EQ(run({jamlab(), "run", (dir / "one.json").string(), "--db", db.string()}, log), 0)
        << slurp(log);
    a = attempts(db);
    ASSERT_EQ(a.size(), 2u);
    EXPECT_EQ(a[1].state, "succeeded");
    EXPECT_NE(a[1].resume_from.find("checkpoint-yield.bin"), std::string::npos);
    EXPECT_EQ(slurp(fs::path(a[1].work_dir) / "final.extxyz"), expected) << "signal " << sig;
  }
}

TEST(Interrupt, ASecondSignalStopsTheWorkersAtOnce) {
  if (!fs::exists(test::bin_dir() / "jamlab-worker")) GTEST_SKIP() << "needs jamlab-worker";
  TempDir dir;
  std::ofstream(dir / "one.json") << kOneJob;
  const pid_t pid = start_and_wait_for_steps(dir / "one.json", dir / "q.db", dir / "q.log");
  ::kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << slurp(dir / "q.log");
  const auto a = attempts(dir / "q.db");
  ASSERT_EQ(a.size(), 1u);
  // Cancelled, or yielded when the worker was quicker than the second signal.
  EXPECT_TRUE(a[0].state == "cancelled" || a[0].state == "yielded") << a[0].state;
  EXPECT_FALSE(alive(static_cast<pid_t>(a[0].pid))) << "a worker was left running";
}

}  // namespace
}  // namespace jamlab::orch
