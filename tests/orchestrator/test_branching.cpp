// Bisection by branching (issue 5) with the fake executor: the trunk (the probe at hi) writes
// compression checkpoints, every later probe starts from the one just below its phi, and a
// missing checkpoint makes a probe compress from scratch instead of failing the study.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "db/migrations.hpp"
#include "sched/scheduler.hpp"
#include "study/study_parser.hpp"
#include "test_support.hpp"
#include "util/canonical_json.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;
using test::TempDir;
namespace fs = std::filesystem;

json study(bool branching, int probes_per_round = 1, bool verify_bracket = true) {
  json s = {
      {"name", "branch"},
      {"seed", 7},
      {"base",
       {{"scene", {{"n", 64}, {"force_law", "emulsion_linear"}}}, {"protocol", {{"rate", 0.01}}}}},
      {"execution", {{"max_attempts", 2}, {"timeout_s", 100}}},
      {"stages",
       {{{"name", "phi_c"},
         {"kind", "bisection"},
         {"lo", 0.55},
         {"hi", 0.70},
         {"tolerance", 0.002},
         {"max_probes", 14},
         {"probes_per_round", probes_per_round},
         {"verify_bracket", verify_bracket}}}}};
  if (!branching) s["stages"][0]["branching"] = false;
  return s;
}

// The fake worker: a job with checkpoint_phi lists (and, when `write_files`, writes) a
// checkpoint per mark below its target, at a phi just above the mark, as the real one does.
FakeOutcome fake_with_checkpoints(const json& job, bool write_files) {
  FakeOutcome o;
  o.result = test::fake_result(job);
  double phi = job["protocol"]["phi"].get<double>();
  bool branched = job["protocol"].contains("start");
  (*o.result)["steps"] = branched ? 100 : 1000;
  if (job["protocol"].contains("checkpoint_phi")) {
    json cps = json::array();
    for (double m : job["protocol"]["checkpoint_phi"]) {
      if (m >= phi) continue;
      std::string name = fmt::format("checkpoint-phi-{:.6f}.bin", m);
      cps.push_back({{"phi", m + 1e-7}, {"step", static_cast<int>(m * 1000)}, {"path", name}});
      if (write_files) o.files[name] = "checkpoint";
    }
    (*o.result)["checkpoints"] = cps;
  }
  return o;
}

struct BisectRun {
  TempDir dir;
  std::unique_ptr<Db> db;
  Study st;
  RunSummary summary;
  explicit BisectRun(const json& s) : st(parse_study(s)) {
    db = std::make_unique<Db>(dir / "study.db");
    migrate(*db);
  }
  RunSummary go(FakeExecutor& exec, int slots = 1) {
    SchedulerOptions o;
    o.slots = slots;
    o.runs_dir = dir / "runs";
    o.host = "test-host";
    o.pid = 1;
    o.poll = std::chrono::milliseconds(0);
    Scheduler s(*db, st, exec, o);
    summary = s.run();
    return summary;
  }
  std::int64_t scalar(const std::string& sql) {
    Statement q(*db, sql);
    q.step();
    return q.is_null(0) ? -1 : q.int64(0);
  }
  std::string bracket() {
    Statement q(*db, "SELECT status, lo, hi, phi_c, probes FROM bisections");
    EXPECT_TRUE(q.step());
    std::string out;
    for (int i = 0; i < q.columns(); ++i) out += q.text(i) + "|";
    return out;
  }
  // (round, phi, jammed, pressure, z) of every probe.
  std::string probes() {
    Statement q(*db,
                "SELECT p.round, p.phi, p.jammed, r.pressure, r.z FROM bisection_probes p"
                " JOIN results r ON r.job_id=p.job_id ORDER BY p.round, p.phi");
    std::string out;
    while (q.step()) {
      for (int i = 0; i < q.columns(); ++i) out += q.text(i) + "|";
      out += "\n";
    }
    return out;
  }
};

double hi_of(const json& job) {
  return job["protocol"]["phi"].get<double>();
}

TEST(Branching, LaterProbesStartFromTheTrunkCheckpointJustBelowTheirPhi) {
  BisectRun with(study(true));
  FakeExecutor exec([](const json& j, int) { return fake_with_checkpoints(j, true); });
  auto s = with.go(exec);
  ASSERT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_failed, 0);

  ASSERT_GE(exec.launched.size(), 4u);
  // Round 0: lo and hi from scratch; hi is the trunk with its checkpoint grid.
  const json* trunk = nullptr;
  for (int i = 0; i < 2; ++i) {
    EXPECT_FALSE(exec.launched[i]["protocol"].contains("start")) << exec.launched[i].dump();
    if (hi_of(exec.launched[i]) == 0.70) trunk = &exec.launched[i];
  }
  ASSERT_NE(trunk, nullptr);
  const json& marks = (*trunk)["protocol"]["checkpoint_phi"];
  ASSERT_EQ(marks.size(), 32u);
  EXPECT_DOUBLE_EQ(marks[0].get<double>(), 0.55);
  EXPECT_LT(marks.back().get<double>(), 0.70);
  fs::path trunk_dir =
      fs::absolute(with.dir / "runs" / canonical_hash(*trunk).substr(0, 16) / "attempt-1");

  for (std::size_t i = 2; i < exec.launched.size(); ++i) {
    const json& j = exec.launched[i];
    double phi = hi_of(j);
    ASSERT_TRUE(j["protocol"].contains("start")) << j.dump();
    EXPECT_EQ(j["protocol"]["start"]["kind"], "checkpoint");
    EXPECT_FALSE(j["protocol"].contains("checkpoint_phi"));
    // The largest mark whose checkpoint (at mark + 1e-7) lies below phi.
    double best = -1;
    for (double m : marks)
      if (m + 1e-7 < phi) best = std::max(best, m);
    ASSERT_GT(best, 0);
    fs::path expected = trunk_dir / fmt::format("checkpoint-phi-{:.6f}.bin", best);
    EXPECT_EQ(j["protocol"]["start"]["path"].get<std::string>(), expected.string()) << phi;
    EXPECT_TRUE(fs::is_regular_file(expected));
  }
  // The branch is recorded: one event per branched probe, naming the trunk job.
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.branch'"),
            static_cast<std::int64_t>(exec.launched.size() - 2));
  EXPECT_EQ(with.scalar("SELECT COUNT(DISTINCT json_extract(detail, '$.trunk_job')) FROM events"
                        " WHERE kind='bisection.branch'"),
            1);

  // The same bisection without branching: same probes, same answers, same bracket.
  BisectRun without(study(false));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  without.go(plain);
  for (const auto& j : plain.launched) {
    EXPECT_FALSE(j["protocol"].contains("start"));
    EXPECT_FALSE(j["protocol"].contains("checkpoint_phi"));
  }
  EXPECT_EQ(plain.launched.size(), exec.launched.size());
  EXPECT_EQ(with.bracket(), without.bracket());
  EXPECT_EQ(with.probes(), without.probes());
  EXPECT_LT(with.scalar("SELECT SUM(steps) FROM results"),
            without.scalar("SELECT SUM(steps) FROM results"));
}

TEST(Branching, WithoutVerifyBracketATrunkJobRunsFirst) {
  BisectRun with(study(true, 1, false));
  FakeExecutor exec([](const json& j, int) { return fake_with_checkpoints(j, true); });
  auto s = with.go(exec, 2);
  ASSERT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_failed, 0);
  int from_scratch = 0, trunks = 0;
  for (const auto& j : exec.launched) {
    if (j["protocol"].contains("checkpoint_phi")) ++trunks;
    if (!j["protocol"].contains("start")) ++from_scratch;
  }
  EXPECT_EQ(trunks, 1);
  EXPECT_EQ(from_scratch, 2);  // the trunk and the first round's midpoint
  BisectRun without(study(false, 1, false));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  without.go(plain, 2);
  EXPECT_EQ(with.bracket(), without.bracket());
  EXPECT_EQ(with.probes(), without.probes());
}

// The trunk's result lists checkpoints whose files are gone: every probe compresses from
// scratch and the study finishes as without branching.
TEST(Branching, MissingCheckpointFilesMeanProbesFromScratch) {
  BisectRun with(study(true));
  FakeExecutor exec([](const json& j, int) { return fake_with_checkpoints(j, false); });
  auto s = with.go(exec);
  ASSERT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_failed, 0);
  for (const auto& j : exec.launched) EXPECT_FALSE(j["protocol"].contains("start")) << j.dump();
  EXPECT_GT(with.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.branch_missing'"), 0);
  BisectRun without(study(false));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  without.go(plain);
  EXPECT_EQ(with.bracket(), without.bracket());
  EXPECT_EQ(with.probes(), without.probes());
}

// Checkpoints deleted after branched probes were created but before they ran: the scheduler
// fails such a probe without launching it, the bisection replaces it by the same phi from
// scratch, and the study ends without failed jobs and with the same answer.
TEST(Branching, CheckpointDeletedBeforeLaunchFallsBackToScratch) {
  BisectRun with(study(true, 2));
  fs::path runs = with.dir / "runs";
  FakeExecutor exec([&](const json& j, int) {
    if (j["protocol"].contains("start")) {
      // The first branched probe to start cleans up the trunk's directory.
      for (const auto& e : fs::recursive_directory_iterator(runs))
        if (e.path().filename().string().rfind("checkpoint-", 0) == 0) fs::remove(e.path());
    }
    return fake_with_checkpoints(j, true);
  });
  auto s = with.go(exec, 1);
  ASSERT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_failed, 0);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM jobs WHERE failure_reason LIKE "
                        "'checkpoint_missing%'"),
            1);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.branch_fallback'"), 1);
  // No probe of the bisection points at the failed job any more.
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM bisection_probes p JOIN jobs j ON j.id=p.job_id"
                        " WHERE j.state != 'done'"),
            0);
  BisectRun without(study(false, 2));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  without.go(plain, 1);
  EXPECT_EQ(with.bracket(), without.bracket());
  EXPECT_EQ(with.probes(), without.probes());
}

// The worker refusing the first job for which `fail` holds as a broken start file would, and
// running every other one.
FakeOutcome fail_first_branched(const json& job, bool fail, bool& failed_once) {
  if (!fail || failed_once) return fake_with_checkpoints(job, true);
  failed_once = true;
  FakeOutcome o;
  o.exit_code = 2;
  o.result = json{{"status", "error"}, {"message", "protocol.start.path: cannot open"}};
  return o;
}

// A branched probe whose worker fails (bad input: the checkpoint vanished while it started)
// is replaced the same way.
TEST(Branching, FailedBranchedProbeIsRerunFromScratch) {
  BisectRun with(study(true));
  bool failed_once = false;
  FakeExecutor exec([&](const json& j, int) {
    return fail_first_branched(j, j["protocol"].contains("start"), failed_once);
  });
  auto s = with.go(exec);
  ASSERT_TRUE(s.finished);
  EXPECT_TRUE(failed_once);
  EXPECT_EQ(s.jobs_failed, 0);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.branch_fallback'"), 1);
  BisectRun without(study(false));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  without.go(plain);
  EXPECT_EQ(with.bracket(), without.bracket());
  EXPECT_EQ(with.probes(), without.probes());
}

json study_with_scaling(bool branching) {
  json s = study(branching);
  s["stages"].push_back({{"name", "scaling"},
                         {"kind", "scaling"},
                         {"bisection", "phi_c"},
                         {"dphi", {{"min", 0.002}, {"max", 0.05}, {"count", 6}}},
                         {"min_points", 4}});
  return s;
}

// The scaling packings compress from the same trunk as the probes, and the fit they make is the
// one from packings compressed from scratch; a branched packing that fails is rerun from
// scratch, so a vanished checkpoint costs a compression, never a point of the fit.
TEST(Branching, ScalingPackingsStartFromTheTrunkToo) {
  BisectRun with(study_with_scaling(true));
  bool failed_once = false;
  FakeExecutor exec([&](const json& j, int) {
    // Probes sit on the bisection's dyadic grid in [0.55, 0.70]; scaling packings do not.
    const double grid = (j["protocol"]["phi"].get<double>() - 0.55) / 0.15 * 1024;
    const bool scaling = std::fabs(grid - std::round(grid)) > 1e-6;
    return fail_first_branched(j, scaling && j["protocol"].contains("start"), failed_once);
  });
  const RunSummary s = with.go(exec);
  ASSERT_TRUE(s.finished);
  EXPECT_TRUE(failed_once);
  EXPECT_EQ(s.jobs_failed, 0);  // replaced, so not a failure of the study
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='scaling.branch_fallback'"), 1);
  const std::int64_t branched = with.scalar(
      "SELECT COUNT(*) FROM jobs j JOIN job_uses u ON u.job_id=j.id WHERE u.role='scaling'"
      " AND json_extract(j.spec, '$.protocol.start.kind')='checkpoint'");
  EXPECT_EQ(branched, 6);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='scaling.branch'"), 6);
  // The failed one, and its replacement from scratch, which the fit uses.
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM jobs j JOIN job_uses u ON u.job_id=j.id"
                        " WHERE u.role='scaling' AND j.state='failed'"),
            1);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM jobs j JOIN job_uses u ON u.job_id=j.id"
                        " WHERE u.role='scaling' AND j.spec NOT LIKE '%checkpoint%'"),
            1);

  BisectRun without(study_with_scaling(false));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  ASSERT_TRUE(without.go(plain).finished);
  EXPECT_EQ(without.scalar("SELECT COUNT(*) FROM events WHERE kind='scaling.branch'"), 0);
  auto fits = [](BisectRun& r) {
    Statement q(*r.db, "SELECT mode, status, n_points, z_c, alpha, beta FROM fits ORDER BY mode");
    std::string out;
    while (q.step())
      for (int i = 0; i < q.columns(); ++i) out += q.text(i) + "|";
    return out;
  };
  EXPECT_FALSE(fits(with).empty());
  EXPECT_EQ(fits(with), fits(without));
  EXPECT_LT(with.scalar("SELECT SUM(steps) FROM results"),
            without.scalar("SELECT SUM(steps) FROM results"));
}

// branch_lo: the verify round's lo probe waits for the trunk and starts from its checkpoint
// a mark below lo, so that no job but the trunk compresses from scratch, scaling packings
// included; the bisection and the fit are the ones without it.
TEST(Branching, LoProbeBranchesFromTheTrunkWithBranchLo) {
  json s = study_with_scaling(true);
  s["stages"][0]["branch_lo"] = true;
  BisectRun with(s);
  FakeExecutor exec([](const json& j, int) { return fake_with_checkpoints(j, true); });
  const RunSummary r = with.go(exec, 2);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.jobs_failed, 0);
  ASSERT_GE(exec.launched.size(), 3u);
  // The trunk runs first and alone, with a 33rd mark a step under lo.
  const json& trunk = exec.launched[0];
  EXPECT_EQ(hi_of(trunk), 0.70);
  const json& marks = trunk["protocol"]["checkpoint_phi"];
  ASSERT_EQ(marks.size(), 33u);
  EXPECT_DOUBLE_EQ(marks[0].get<double>(), 0.55 - 0.15 / 32);
  EXPECT_DOUBLE_EQ(marks[1].get<double>(), 0.55);
  // Then lo, from that mark's checkpoint; every job after the trunk is branched.
  EXPECT_EQ(hi_of(exec.launched[1]), 0.55);
  for (std::size_t i = 1; i < exec.launched.size(); ++i)
    EXPECT_TRUE(exec.launched[i]["protocol"].contains("start")) << exec.launched[i].dump();
  EXPECT_NE(exec.launched[1]["protocol"]["start"]["path"].get<std::string>().find(
                fmt::format("checkpoint-phi-{:.6f}.bin", marks[0].get<double>())),
            std::string::npos);
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM events WHERE kind='scaling.branch'"), 6);
  // The same bisection as with the lo probe compressed from scratch, in fewer steps.
  BisectRun plain_run(study_with_scaling(true));
  FakeExecutor plain([](const json& j, int) { return fake_with_checkpoints(j, true); });
  ASSERT_TRUE(plain_run.go(plain, 2).finished);
  EXPECT_EQ(with.bracket(), plain_run.bracket());
  EXPECT_EQ(with.probes(), plain_run.probes());
  EXPECT_EQ(with.scalar("SELECT COUNT(*) FROM fits WHERE status='ok'"),
            plain_run.scalar("SELECT COUNT(*) FROM fits WHERE status='ok'"));
  EXPECT_LT(with.scalar("SELECT SUM(steps) FROM results"),
            plain_run.scalar("SELECT SUM(steps) FROM results"));
}

TEST(Branching, StudyFieldIsValidated) {
  json s = study(true);
  s["stages"][0]["branching"] = "yes";
  try {
    parse_study(s);
    FAIL() << "accepted branching: \"yes\"";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("stages[0].branching"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(parse_study(study(true)).stages[0].bisection.branching);
  EXPECT_FALSE(parse_study(study(false)).stages[0].bisection.branching);
  // branch_lo needs a trunk and a verify round whose lo probe it can branch.
  json lone = study(true, 1, false);
  lone["stages"][0]["branch_lo"] = true;
  try {
    parse_study(lone);
    FAIL() << "accepted branch_lo without verify_bracket";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("stages[0].branch_lo: needs branching and verify_bracket"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace jamlab::orch
