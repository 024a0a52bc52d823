// The real binaries: `jamlab` driving `jamlab-worker` on a tiny study, killed with SIGKILL in
// the middle and restarted, must end where an uninterrupted run ends. The CLI tests that need
// no worker run always.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "db/db.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using test::TempDir;
namespace fs = std::filesystem;
using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;

using test::bin_dir;

using test::slurp;

std::string jamlab() {
  return (bin_dir() / "jamlab").string();
}

TEST(Cli, ValidateAndBadStudy) {
  TempDir dir;
  fs::path src = test::source_dir();
  EXPECT_EQ(run({jamlab(), "validate", (src / "studies/quickstart.json").string()}, dir / "log"), 0)
      << slurp(dir / "log");
  std::ofstream(dir / "bad.json") << R"({"name": "b", "base": {"scene": {}, "protocol": {}},
    "stages": [{"name": "x", "kind": "bisection", "lo": 0.7, "hi": 0.6, "tolerance": 0}]})";
  EXPECT_EQ(run({jamlab(), "run", (dir / "bad.json").string(), "--db", (dir / "b.db").string()},
                dir / "log2"),
            2);
  std::string log = slurp(dir / "log2");
  EXPECT_NE(log.find("stages[0].lo: must be less than hi (0.6), got 0.7"), std::string::npos)
      << log;
  EXPECT_NE(log.find("stages[0].tolerance: must lie in (0, inf), got 0"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "b.db"));  // nothing runs, nothing is created
}

TEST(Cli, DryRunAndEmptyDatabaseCommands) {
  TempDir dir;
  fs::path src = test::source_dir();
  std::string db = (dir / "q.db").string();
  EXPECT_EQ(run({jamlab(), "run", (src / "studies/quickstart.json").string(), "--db", db,
                 "--executor", "dry-run"},
                dir / "log"),
            0)
      << slurp(dir / "log");
  EXPECT_NE(slurp(dir / "log").find("jamlab-worker run"), std::string::npos);
  EXPECT_EQ(run({jamlab(), "status", "--db", db}, dir / "s"), 0) << slurp(dir / "s");
  EXPECT_EQ(run({jamlab(), "report", "--db", db}, dir / "r"), 0) << slurp(dir / "r");
  EXPECT_EQ(run({jamlab(), "export", "--db", db, "--table", "v_results", "--csv"}, dir / "e"), 0);
  EXPECT_EQ(slurp(dir / "e").rfind("job_id,hash,", 0), 0u) << slurp(dir / "e");
  EXPECT_NE(
      run({jamlab(), "export", "--db", db, "--table", "x; DROP TABLE jobs", "--csv"}, dir / "e2"),
      0);
  EXPECT_NE(run({jamlab(), "status", "--db", (dir / "missing.db").string()}, dir / "m"), 0);
}

// One emulsion history: a coarse bisection, four scaling packings and a small grid (so that
// there is always something left to interrupt, whatever the bisection finds).
const char* kStudy = R"({
  "name": "e2e", "seed": 11,
  "base": {"scene": {"n": 128, "force_law": "emulsion_linear", "material": "silicone_droplets",
                     "friction": 0},
           "protocol": {"rate": 0.015}},
  "execution": {"threads_per_worker": 1, "max_attempts": 2, "timeout_s": 600},
  "stages": [
    {"name": "phi_c", "kind": "bisection", "lo": 0.58, "hi": 0.68, "tolerance": 0.03,
     "max_probes": 5},
    {"name": "scaling", "kind": "scaling", "bisection": "phi_c",
     "dphi": [0.005, 0.01, 0.02, 0.04], "min_points": 4},
    {"name": "grid", "kind": "grid", "axes": {"protocol.phi": [0.60, 0.62, 0.64, 0.66]}}
  ]})";

// 0: all done; 4: finished with failed jobs (the physics decides, not the orchestrator).
bool finished(int rc) {
  return rc == 0 || rc == 4;
}

std::string fingerprint(const fs::path& file) {
  Db db(file);
  std::string out;
  auto dump = [&](const std::string& sql) {
    Statement q(db, sql);
    while (q.step()) {
      for (int i = 0; i < q.columns(); ++i) out += q.text(i) + "|";
      out += "\n";
    }
  };
  // Branched probes name their trunk's checkpoint by absolute path (which differs between
  // databases and attempt numbers): jobs are compared by their spec without it.
  dump(
      "SELECT json_remove(j.spec, '$.protocol.start.path') AS s, j.state, r.status,"
      " r.classification, r.phi, r.pressure, r.z, r.steps"
      " FROM jobs j LEFT JOIN results r ON r.job_id=j.id ORDER BY s");
  dump(
      "SELECT h.hash, b.status, b.lo, b.hi, b.phi_c, b.probes, b.anomalies FROM bisections b"
      " JOIN histories h ON h.id=b.history_id ORDER BY h.hash");
  dump(
      "SELECT h.hash, f.mode, f.status, f.phi_c, f.alpha, f.beta, f.z_c FROM fits f"
      " JOIN histories h ON h.id=f.history_id ORDER BY h.hash, f.mode");
  return out;
}

TEST(EndToEnd, KilledAndResumedEqualsUninterrupted) {
  fs::path worker = bin_dir() / "jamlab-worker";
  if (!fs::exists(worker))
    GTEST_SKIP() << worker << " does not exist (build target jamlab-worker); the end-to-end test "
                 << "needs the real worker";
  TempDir dir;
  std::ofstream(dir / "study.json") << kStudy;
  std::string study = (dir / "study.json").string();

  auto t0 = std::chrono::steady_clock::now();
  int rc =
      run({jamlab(), "run", study, "--db", (dir / "a.db").string(), "--jobs", "2"}, dir / "a.log");
  ASSERT_TRUE(finished(rc)) << "rc " << rc << "\n" << slurp(dir / "a.log");
  double uninterrupted_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The same study, killed with SIGKILL once the first results are in.
  fs::path b = dir / "b.db";
  pid_t pid = spawn({jamlab(), "run", study, "--db", b.string(), "--jobs", "2"}, dir / "b.log");
  ASSERT_GT(pid, 0);
  bool killed = false;
  auto deadline = std::chrono::steady_clock::now() +
                  std::chrono::duration<double>(std::max(60.0, 3 * uninterrupted_s));
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!fs::exists(b)) continue;
    // Reading while it runs: WAL keeps both sides working.
    Db reader(b);
    Statement has(reader, "SELECT 1 FROM sqlite_master WHERE name='results'");
    if (!has.step()) continue;
    Statement n(reader, "SELECT COUNT(*) FROM results");
    n.step();
    if (n.int64(0) >= 2) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
  }
  int first = wait_exit(pid);
  ASSERT_TRUE(killed) << "the run ended (rc " << first << ") before it could be killed:\n"
                      << slurp(dir / "b.log");
  EXPECT_EQ(first, 128 + SIGKILL);
  int rc2 = run({jamlab(), "run", study, "--db", b.string(), "--jobs", "2"}, dir / "b.log");
  EXPECT_EQ(rc2, rc) << slurp(dir / "b.log");

  EXPECT_EQ(fingerprint(b), fingerprint(dir / "a.db"));
  Db db(b);
  Statement sessions(db, "SELECT COUNT(*), SUM(end_reason='died') FROM sessions");
  sessions.step();
  EXPECT_EQ(sessions.int64(0), 2);
  EXPECT_EQ(sessions.int64(1), 1);
  Statement open(db, "SELECT COUNT(*) FROM jobs WHERE state IN ('pending', 'running')");
  open.step();
  EXPECT_EQ(open.int64(0), 0);
  Statement phi_c(db, "SELECT status FROM v_phi_c");
  ASSERT_TRUE(phi_c.step());
  EXPECT_NE(phi_c.text(0), "running");
  EXPECT_EQ(run({jamlab(), "report", "--db", b.string()}, dir / "report"), 0);
  EXPECT_NE(slurp(dir / "report").find("Emulsion"), std::string::npos) << slurp(dir / "report");
}

// Bisection by branching against the same bisection with "branching": false, with the real
// worker on about 100 droplets: the same bracket and phi_c, per-probe pressure and Z equal to
// the last bit, and fewer simulated steps in all; with "branch_lo" fewer still.
const char* kBranchStudy = R"({
  "name": "branch", "seed": 5,
  "base": {"scene": {"n": 100, "force_law": "emulsion_nonlinear", "material": "silicone_droplets",
                     "friction": 0},
           "protocol": {"rate": 0.015}},
  "execution": {"threads_per_worker": 1, "max_attempts": 2, "timeout_s": 600},
  "stages": [
    {"name": "phi_c", "kind": "bisection", "lo": 0.58, "hi": 0.70, "tolerance": 0.004,
     "max_probes": 7, "jammed": {"pressure_above": 1.0}BRANCHING}
  ]})";

struct ProbeRow {
  int round;
  double phi, pressure, z;
  std::int64_t jammed, steps;
  bool branched;
};

std::vector<ProbeRow> probe_rows(Db& db) {
  std::vector<ProbeRow> out;
  Statement q(db,
              "SELECT p.round, p.phi, r.pressure, r.z, p.jammed, r.steps,"
              " json_extract(j.spec, '$.protocol.start.kind') IS 'checkpoint'"
              " FROM bisection_probes p JOIN jobs j ON j.id=p.job_id"
              " JOIN results r ON r.job_id=p.job_id ORDER BY p.round, p.phi");
  while (q.step())
    out.push_back({static_cast<int>(q.int64(0)), q.real(1), q.real(2), q.real(3), q.int64(4),
                   q.int64(5), q.int64(6) != 0});
  return out;
}

TEST(EndToEnd, BranchingBisectionEqualsUnbranchedWithFewerSteps) {
  fs::path worker = bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " does not exist (build target jamlab-worker)";
  TempDir dir;
  auto write = [&](const std::string& name, const std::string& branching) {
    std::string text = kBranchStudy;
    text.replace(text.find("BRANCHING"), 9, branching);
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  std::string on = write("on.json", ""), off = write("off.json", R"(, "branching": false)");
  ASSERT_EQ(
      run({jamlab(), "run", on, "--db", (dir / "on.db").string(), "--jobs", "2"}, dir / "on.log"),
      0)
      << slurp(dir / "on.log");
  ASSERT_EQ(run({jamlab(), "run", off, "--db", (dir / "off.db").string(), "--jobs", "2"},
                dir / "off.log"),
            0)
      << slurp(dir / "off.log");
  Db a(dir / "on.db"), b(dir / "off.db");
  auto bracket = [](Db& db) {
    Statement q(db, "SELECT status, lo, hi, phi_c, probes FROM bisections");
    EXPECT_TRUE(q.step());
    return std::make_tuple(q.text(0), q.real(1), q.real(2), q.real(3), q.int64(4));
  };
  EXPECT_EQ(bracket(a), bracket(b));
  auto pa = probe_rows(a), pb = probe_rows(b);
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_GE(pa.size(), 4u);
  int branched = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].round, pb[i].round);
    EXPECT_EQ(pa[i].phi, pb[i].phi);
    EXPECT_EQ(pa[i].pressure, pb[i].pressure) << "phi " << pa[i].phi;  // bit-identical
    EXPECT_EQ(pa[i].z, pb[i].z) << "phi " << pa[i].phi;
    EXPECT_EQ(pa[i].jammed, pb[i].jammed);
    EXPECT_FALSE(pb[i].branched);
    if (pa[i].branched) {
      ++branched;
      EXPECT_LT(pa[i].steps, pb[i].steps) << "phi " << pa[i].phi;
    }
  }
  EXPECT_EQ(branched, static_cast<int>(pa.size()) - 2);  // all but lo and hi
  auto total_steps = [](Db& db) {
    Statement q(db, "SELECT SUM(steps) FROM results");
    q.step();
    return q.int64(0);
  };
  EXPECT_LT(total_steps(a), total_steps(b));
  // With branch_lo the lo probe branches too, from a mark under lo: the history is compressed
  // once, and still every probe ends in the same bits.
  std::string once = write("once.json", R"(, "branch_lo": true)");
  ASSERT_EQ(run({jamlab(), "run", once, "--db", (dir / "once.db").string(), "--jobs", "2"},
                dir / "once.log"),
            0)
      << slurp(dir / "once.log");
  Db c(dir / "once.db");
  EXPECT_EQ(bracket(c), bracket(b));
  auto pc = probe_rows(c);
  ASSERT_EQ(pc.size(), pb.size());
  int branched_once = 0;
  for (std::size_t i = 0; i < pc.size(); ++i) {
    EXPECT_EQ(pc[i].phi, pb[i].phi);
    EXPECT_EQ(pc[i].pressure, pb[i].pressure) << "phi " << pc[i].phi;
    EXPECT_EQ(pc[i].z, pb[i].z) << "phi " << pc[i].phi;
    EXPECT_EQ(pc[i].jammed, pb[i].jammed);
    branched_once += pc[i].branched;
  }
  EXPECT_EQ(branched_once, static_cast<int>(pc.size()) - 1);  // all but the trunk
  EXPECT_LT(total_steps(c), total_steps(a));
  // jamlab status reports the cost of each bisection.
  EXPECT_EQ(run({jamlab(), "status", "--db", (dir / "on.db").string()}, dir / "status"), 0);
  EXPECT_NE(slurp(dir / "status").find(fmt::format("cost: {} steps", total_steps(a))),
            std::string::npos)
      << slurp(dir / "status");
}

}  // namespace
}  // namespace jamlab::orch
