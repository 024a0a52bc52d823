#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "db/migrations.hpp"
#include "exec/dry_run_executor.hpp"
#include "logic/seed_statistics.hpp"
#include "sched/scheduler.hpp"
#include "study/study_parser.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;
using test::TempDir;

struct Harness {
  TempDir dir;
  std::unique_ptr<Db> db;
  Study study;

  explicit Harness(const json& s) : study(parse_study(s)) { reopen(); }
  void reopen() {
    db.reset();
    db = std::make_unique<Db>(dir / "study.db");
    migrate(*db);
  }
  SchedulerOptions options(int slots = 2) {
    SchedulerOptions o;
    o.slots = slots;
    o.runs_dir = dir / "runs";
    o.host = "test-host";
    o.pid = 1;  // never alive as "jamlab": an old session of ours counts as dead
    o.poll = std::chrono::milliseconds(0);
    return o;
  }
  RunSummary run(FakeExecutor& exec, SchedulerOptions o) {
    Scheduler s(*db, study, exec, o);
    return s.run();
  }
  RunSummary run(FakeExecutor& exec, int slots = 2) { return run(exec, options(slots)); }
  std::int64_t scalar(const std::string& sql) {
    Statement q(*db, sql);
    q.step();
    return q.is_null(0) ? -1 : q.int64(0);
  }
  std::string text(const std::string& sql) {
    Statement q(*db, sql);
    if (!q.step()) return "";
    return q.text(0);
  }
  // Everything a user would compare between two runs, without timings and ids.
  std::string fingerprint() {
    std::string out;
    Statement r(
        *db,
        "SELECT j.hash, j.state, r.status, r.classification, r.phi, r.pressure, r.z FROM jobs j"
        " LEFT JOIN results r ON r.job_id=j.id ORDER BY j.hash");
    while (r.step()) {
      for (int i = 0; i < r.columns(); ++i) out += r.text(i) + "|";
      out += "\n";
    }
    Statement b(
        *db,
        "SELECT h.hash, b.status, b.lo, b.hi, b.phi_c, b.probes, b.anomalies FROM bisections b"
        " JOIN histories h ON h.id=b.history_id ORDER BY h.hash");
    while (b.step()) {
      for (int i = 0; i < b.columns(); ++i) out += b.text(i) + "|";
      out += "\n";
    }
    Statement f(
        *db,
        "SELECT h.hash, f.mode, f.status, f.phi_c, f.alpha, f.beta, f.z_c, f.n_points FROM fits f"
        " JOIN histories h ON h.id=f.history_id ORDER BY h.hash, f.mode");
    while (f.step()) {
      for (int i = 0; i < f.columns(); ++i) out += f.text(i) + "|";
      out += "\n";
    }
    return out;
  }
};

// A fake run in which the job at phi = 0.6 ends after one tick and every other after five.
FakeOutcome phi_060_ends_first(const json& j, int attempt) {
  auto o = test::fake_ok(j, attempt);
  o.ticks = j["protocol"]["phi"] == 0.6 ? 1 : 5;
  return o;
}

json grid_study(std::vector<double> phis, std::vector<double> rates) {
  return {{"name", "grid"},
          {"seed", 1},
          {"base", {{"scene", {{"n", 10}}}, {"protocol", json::object()}}},
          {"execution", {{"max_attempts", 3}, {"timeout_s", 50}}},
          {"stages",
           {{{"name", "g"},
             {"kind", "grid"},
             {"axes", {{"protocol.phi", phis}, {"protocol.rate", rates}}}}}}};
}

TEST(Scheduler, GridRunsEveryPointOnceAndARerunDuplicatesNothing) {
  Harness h(grid_study({0.6, 0.62, 0.64}, {0.01, 0.1}));
  FakeExecutor exec(test::fake_ok);
  auto s = h.run(exec);
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(exec.launched.size(), 6u);
  EXPECT_EQ(s.jobs_done, 6);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM results"), 6);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM distributions WHERE kind='z_distribution'"), 6);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM measurements WHERE name='gamma'"), 6);
  EXPECT_EQ(h.text("SELECT status FROM stages"), "done");
  FakeExecutor again(test::fake_ok);
  auto s2 = h.run(again);
  EXPECT_TRUE(s2.finished);
  EXPECT_TRUE(again.launched.empty());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs"), 6);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM studies"), 1);
}

TEST(Scheduler, EveryStateChangeHasItsEvent) {
  Harness h(grid_study({0.6, 0.62}, {0.01}));
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='job.created'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.started'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.succeeded'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='result.ingested'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='job.done'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE pid IS NOT NULL AND host='fakehost'"
                     " AND ended_at IS NOT NULL AND exit_code=0 AND reason='ok'"),
            2);
}

TEST(Scheduler, SeedsAreDerivedAndStable) {
  Harness h(grid_study({0.6, 0.62}, {0.01, 0.1}));
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  std::set<std::int64_t> seeds;
  for (const auto& j : exec.launched) seeds.insert(j["scene"]["seed"].get<std::int64_t>());
  EXPECT_EQ(seeds.size(), 2u);  // one per rate (history), shared by both phis
  Harness other(grid_study({0.6, 0.62}, {0.01, 0.1}));
  FakeExecutor exec2(test::fake_ok);
  other.run(exec2);
  EXPECT_EQ(exec.launched, exec2.launched);
}

TEST(Scheduler, JobsLimitIsRespected) {
  for (int slots : {1, 2, 3}) {
    Harness h(grid_study({0.6, 0.61, 0.62, 0.63, 0.64}, {0.01, 0.1}));
    FakeExecutor exec([](const json& j, int a) {
      auto o = test::fake_ok(j, a);
      o.ticks = 3;
      return o;
    });
    h.run(exec, slots);
    EXPECT_EQ(exec.max_concurrent, slots);
    EXPECT_EQ(exec.launched.size(), 10u);
  }
}

TEST(Scheduler, OrderingProbesFirstThenGridInStudyOrder) {
  json s = test::small_study(true);
  s["stages"].erase(1);  // no scaling: probes then grid
  Harness h(s);
  FakeExecutor exec(test::fake_ok);
  h.run(exec, 1);
  ASSERT_EQ(exec.launched.size(), 2u * (2 + 4) + 6u);
  std::vector<std::pair<double, double>> grid_order;
  bool grid_started = false;
  for (const auto& j : exec.launched) {
    bool grid = !j["scene"].contains("force_law");
    if (grid) grid_started = true;
    if (grid)
      grid_order.emplace_back(j["protocol"]["phi"], j["protocol"]["rate"]);
    else
      EXPECT_FALSE(grid_started) << "a probe ran after grid jobs: " << j.dump();
  }
  // Grid jobs in the order written: phi axis outer, rate inner (rate 0.01 duplicates none).
  std::vector<std::pair<double, double>> expect = {{0.60, 0.01}, {0.60, 0.1},  {0.62, 0.01},
                                                   {0.62, 0.1},  {0.64, 0.01}, {0.64, 0.1}};
  EXPECT_EQ(grid_order, expect);
}

TEST(Scheduler, BisectionFindsPhiCForEachHistory) {
  Harness h(test::small_study());
  FakeExecutor exec(test::fake_ok);
  auto s = h.run(exec);
  EXPECT_TRUE(s.finished);
  Statement q(
      *h.db,
      "SELECT force_law, status, lo, hi, phi_c, probes, anomalies FROM v_phi_c ORDER BY force_law");
  int n = 0;
  while (q.step()) {
    double truth = q.text(0) == "emulsion_linear" ? 0.645 : 0.60;
    EXPECT_EQ(q.text(1), "converged");
    EXPECT_LT(q.real(2), truth);
    EXPECT_GE(q.real(3), truth);
    EXPECT_LE(q.real(3) - q.real(2), 0.01 + 1e-12);
    EXPECT_NEAR(q.real(4), truth, 0.005);
    EXPECT_EQ(q.int64(5), 2 + 4);
    EXPECT_EQ(q.int64(6), 0);
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_GT(h.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.round'"), 0);
}

TEST(Scheduler, ScalingFitsEachHistory) {
  Harness h(test::small_study());
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM fits WHERE status='ok'"), 4);  // 2 histories x 2 modes
  Statement q(*h.db,
              "SELECT system, phi_c, z_c, alpha, beta, phi_c_fit FROM v_table ORDER BY system");
  int n = 0;
  while (q.step()) {
    EXPECT_NEAR(q.real(3), 1.25, 0.05) << q.text(0);  // fake physics: alpha 1.25
    EXPECT_NEAR(q.real(4), 0.5, 0.05) << q.text(0);
    EXPECT_NEAR(q.real(2), 6.0, 0.1) << q.text(0);
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_EQ(h.text("SELECT group_concat(status) FROM (SELECT status FROM stages ORDER BY idx)"),
            "done,done");
}

TEST(Scheduler, NonMonotoneAnswerIsRecorded) {
  json s = test::small_study();
  s["stages"] = {{{"name", "b"},
                  {"kind", "bisection"},
                  {"lo", 0.55},
                  {"hi", 0.70},
                  {"tolerance", 0.01},
                  {"probes_per_round", 3},
                  {"verify_bracket", false}}};
  Harness h(s);
  FakeExecutor exec([](const json& j, int a) {
    auto o = test::fake_ok(j, a);
    double phi = j["protocol"]["phi"];
    if (std::fabs(phi - 0.5875) < 1e-9) {  // a jammed pocket below phi_c
      (*o.result)["classification"] = "jammed";
      (*o.result)["pressure"] = 10.0;
    }
    return o;
  });
  h.run(exec);
  EXPECT_GE(h.scalar("SELECT anomalies FROM bisections"), 1);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM bisection_probes WHERE anomaly=1"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='bisection.anomaly'"), 1);
}

// Fake physics whose phi_c moves with the seed: 0.597, 0.600, 0.603 for seeds 1, 2, 3.
double seed_phi_c(const json& j) {
  return 0.597 + 0.003 * (j["scene"]["seed"].get<int>() - 1);
}

FakeOutcome seed_dependent(const json& j, int attempt) {
  auto o = test::fake_ok(j, attempt);
  double pc = seed_phi_c(j);
  double phi = j["protocol"]["phi"], d = phi - pc;
  bool jammed = d > 0;
  (*o.result)["classification"] = jammed ? "jammed" : "unjammed";
  (*o.result)["pressure"] = jammed ? 2.0e4 * std::pow(d, 1.25) : 0.0;
  (*o.result)["z"] = jammed ? 6.0 + 8.0 * std::pow(d, 0.5) : 2.0;
  return o;
}

// One Hertz-Mindlin history at `seeds` seeds, bisected to 1e-3.
json seeded_study(int seeds) {
  json s = test::small_study();
  s["base"]["scene"]["force_law"] = "hertz_mindlin";
  s["stages"][0].erase("axes");
  s["stages"][0]["seeds"] = seeds;
  s["stages"][0]["tolerance"] = 0.001;
  s["stages"][0]["max_probes"] = 12;
  return s;
}

TEST(Scheduler, SeedsFormOneEnsembleWithAnErrorBar) {
  Harness h(seeded_study(3));
  FakeExecutor exec(seed_dependent);
  h.run(exec);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM v_phi_c WHERE status='converged'"), 3);
  ASSERT_EQ(h.scalar("SELECT COUNT(*) FROM ensembles"), 1);
  Statement e(*h.db,
              "SELECT n_seeds, phi_c_mean, phi_c_sd, phi_c_ci68, phi_half, window_width,"
              " (SELECT AVG(phi_c) FROM v_phi_c), json_array_length(seeds), label, z_c,"
              " z_c_lo, z_c_hi, boot_replicates, contradictions FROM v_ensembles");
  ASSERT_TRUE(e.step());
  EXPECT_EQ(e.int64(0), 3);
  EXPECT_NEAR(e.real(1), e.real(6), 1e-12);  // the mean of the seeds' own phi_c
  EXPECT_NEAR(e.real(1), 0.600, 0.001);
  EXPECT_NEAR(e.real(2), 0.003, 0.001);  // the planted spread, to the bisection tolerance
  EXPECT_NEAR(e.real(3), student_t_quantile(0.841344746, 2) * e.real(2) / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(e.real(4), 0.600, 0.003);
  EXPECT_GT(e.real(5), 0);
  EXPECT_EQ(e.int64(7), 3);
  EXPECT_EQ(e.text(8).find("seed="), std::string::npos) << e.text(8);
  EXPECT_NEAR(e.real(9), 6.0, 0.2);  // pooled Z_c, each seed about its own phi_c
  EXPECT_LE(e.real(10), e.real(9));
  EXPECT_GE(e.real(11), e.real(9));
  EXPECT_GT(e.int64(12), 100);
  EXPECT_EQ(e.int64(13), 0);
  // The pooled fit with phi_c free recovers the planted law exactly, inside the seeds' common
  // bracket. The fixed form holds each seed at its bisection's midpoint, up to half the
  // tolerance off the planted phi_c, which bends noise-free data by far more than its errors:
  // the verdict must say the two forms disagree, and on what.
  Statement f(*h.db,
              "SELECT phi_c_free, fit_lo, fit_hi, z_c_free, alpha_free, free_boot_replicates,"
              " fit_quality, COALESCE(fit_causes, '') FROM v_ensembles");
  ASSERT_TRUE(f.step());
  EXPECT_NEAR(f.real(0), 0.600, 0.001);
  EXPECT_GE(f.real(0), f.real(1) - 1e-9);
  EXPECT_LE(f.real(0), f.real(2) + 1e-9);
  EXPECT_NEAR(f.real(3), 6.0, 0.01);
  EXPECT_NEAR(f.real(4), 1.25, 0.01);
  EXPECT_GT(f.int64(5), 100);
  EXPECT_EQ(f.text(6), "ill-conditioned");
  EXPECT_NE(f.text(7).find("alpha: free 1.25 and fixed"), std::string::npos) << f.text(7);
  // Every history's fits carry a verdict and an interval; v_table carries the ensemble.
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM fits WHERE quality IS NULL"), 0);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM v_table WHERE n_seeds=3 AND phi_c_se > 0"), 3);
  // A rerun finds nothing changed and leaves the estimates as they were.
  std::string before = h.text("SELECT updated_at || fingerprint FROM ensembles");
  h.run(exec);
  EXPECT_EQ(h.text("SELECT updated_at || fingerprint FROM ensembles"), before);
  // A row an older jamlab rewrote after this one migrated the file has a pooled fit but no
  // verdict, under the fingerprint of its own analysis: the next run computes it, though the
  // work it comes from did not change.
  h.db->exec(
      "UPDATE ensembles SET fit_quality = NULL, phi_c_free = NULL,"
      " fingerprint = replace(fingerprint, 'pooled-both-forms;', '')");
  h.run(exec);
  EXPECT_EQ(h.text("SELECT fit_quality FROM ensembles"), "ill-conditioned");
  EXPECT_EQ(h.scalar("SELECT phi_c_free IS NOT NULL FROM ensembles"), 1);
}

// Packings within 0.004 of the planted phi_c = 0.60 stop at relax.max_steps unconverged, as
// FIRE's and damped MD's do near phi_c at N = 10000: the per-history and pooled verdicts must
// say that the fits, and the bracket, rest on them.
FakeOutcome capped_near_phi_c(const json& j, int attempt) {
  auto o = seed_dependent(j, attempt);
  const double phi = j["protocol"]["phi"];
  if (std::fabs(phi - seed_phi_c(j)) < 0.004) (*o.result)["status"] = "not_converged";
  return o;
}

TEST(Scheduler, VerdictsNamePackingsCutOffByTheCap) {
  Harness h(seeded_study(2));
  FakeExecutor exec(capped_near_phi_c);
  h.run(exec);
  ASSERT_EQ(h.scalar("SELECT COUNT(*) FROM v_phi_c WHERE status='converged'"), 2);
  // The oracle: the fixed fit's points that the database holds as not_converged.
  const auto capped = h.scalar(
      "SELECT COUNT(*) FROM fits f, json_each(f.points) p JOIN results r"
      " ON r.job_id = json_extract(p.value, '$[3]') WHERE f.mode = 'fixed'"
      " AND r.status = 'not_converged'");
  EXPECT_GT(capped, 0);
  Statement f(*h.db, "SELECT quality, COALESCE(quality_causes, '') FROM fits");
  int rows = 0;
  while (f.step()) {
    ++rows;
    EXPECT_EQ(f.text(0), "ill-conditioned");
    EXPECT_NE(f.text(1).find("fit points stopped at relax.max_steps"), std::string::npos)
        << f.text(1);
    EXPECT_NE(f.text(1).find("phi_c depends on that cap"), std::string::npos) << f.text(1);
  }
  EXPECT_EQ(rows, 4);  // two seeds, two forms
  EXPECT_EQ(h.text("SELECT fit_quality FROM v_ensembles"), "ill-conditioned");
  EXPECT_NE(h.text("SELECT fit_causes FROM v_ensembles")
                .find("2 of 2 seeds rest on packings stopped at relax.max_steps"),
            std::string::npos)
      << h.text("SELECT fit_causes FROM v_ensembles");
}

// An ensemble's id is a foreign key in v_phi_c: it must not depend on which history finishes
// first, or a study killed and resumed differs from one run straight through.
TEST(Scheduler, EnsembleIdsFollowTheirKeysNotWhoFinishesFirst) {
  Harness h(test::small_study());
  FakeExecutor exec([](const json& j, int a) {
    auto o = test::fake_ok(j, a);
    if (j["scene"]["force_law"] == "emulsion_linear") o.ticks = 8;  // first by key, last done
    return o;
  });
  h.run(exec);
  ASSERT_EQ(h.scalar("SELECT COUNT(*) FROM ensembles"), 2);
  // The premise: the hertz_mindlin history finished first.
  EXPECT_NE(h.text("SELECT json_extract(detail, '$.history') FROM events WHERE kind LIKE 'fit.%'"
                   " ORDER BY id LIMIT 1")
                .find("hertz_mindlin"),
            std::string::npos);
  EXPECT_EQ(h.text("SELECT group_concat(json_extract(key, '$.scene.force_law')) FROM"
                   " (SELECT key FROM ensembles ORDER BY id)"),
            "emulsion_linear,hertz_mindlin");
}

TEST(Scheduler, StopWhenCertainAndItsHorizonReachTheProbesOnly) {
  json s = test::small_study();
  s["stages"][0]["stop_when_certain"] = true;
  s["stages"][0]["certain_horizon"] = 3;
  Harness h(s);
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  EXPECT_GT(h.scalar("SELECT COUNT(*) FROM v_jobs WHERE role='probe'"), 0);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM v_jobs WHERE role='probe' AND"
                     " (json_extract(spec, '$.protocol.relax.stop_when_certain') IS NOT 1 OR"
                     "  json_extract(spec, '$.protocol.relax.certain_horizon') IS NOT 3)"),
            0);
  EXPECT_GT(h.scalar("SELECT COUNT(*) FROM v_jobs WHERE role='scaling'"), 0);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM v_jobs WHERE role='scaling' AND"
                     " (json_extract(spec, '$.protocol.relax.stop_when_certain') IS NOT NULL OR"
                     "  json_extract(spec, '$.protocol.relax.certain_horizon') IS NOT NULL)"),
            0);
}

TEST(Scheduler, ContradictionsCountInTheEnsemble) {
  json s = test::small_study();
  s["base"]["scene"]["force_law"] = "hertz_mindlin";
  s["stages"][0].erase("axes");
  s["stages"][0]["seeds"] = 2;
  Harness h(s);
  FakeExecutor exec([](const json& j, int a) {
    auto o = seed_dependent(j, a);
    double phi = j["protocol"]["phi"];
    if (j["scene"]["seed"] == 1 && phi > 0.635 && phi < 0.66)  // an unjammed scaling packing
      (*o.result)["classification"] = "unjammed", (*o.result)["pressure"] = 0.0;
    return o;
  });
  h.run(exec);
  EXPECT_GE(h.scalar("SELECT COUNT(*) FROM events WHERE kind='history.contradiction'"), 1);
  EXPECT_EQ(h.scalar("SELECT contradictions FROM ensembles"),
            h.scalar("SELECT SUM(contradictions) FROM v_table"));
  EXPECT_GE(h.scalar("SELECT contradictions FROM ensembles"), 1);
}

TEST(Scheduler, PressureThresholdCriterion) {
  json s = test::small_study();
  s["stages"] = {{{"name", "b"},
                  {"kind", "bisection"},
                  {"lo", 0.55},
                  {"hi", 0.70},
                  {"tolerance", 0.005},
                  {"jammed", {{"pressure_above", 100.0}}},
                  {"cases", {{{"scene.force_law", "emulsion_linear"}}}}}};
  Harness h(s);
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  // 2e4 d^1.25 > 100 needs d > 0.0145: the threshold moves the answer up.
  Statement q(*h.db, "SELECT phi_c FROM bisections");
  q.step();
  EXPECT_NEAR(q.real(0), 0.645 + std::pow(100.0 / 2e4, 1 / 1.25), 0.005);
}

TEST(Scheduler, CrashedJobsAreRetriedUpToTheLimit) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor flaky([](const json& j, int attempt) {
    FakeOutcome o;
    if (attempt < 3) {
      o.exit_code = 139;
      return o;
    }
    return test::fake_ok(j, attempt);
  });
  h.run(flaky);
  EXPECT_EQ(flaky.launched_attempt_numbers, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(h.text("SELECT state FROM jobs"), "done");
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE reason='crashed'"), 2);
}

// A worker that yields (SIGUSR1: walltime) leaves checkpoint-yield.bin; the next attempt
// starts from it instead of from scratch, and the yield does not count as a failure.
TEST(Scheduler, YieldedAttemptResumesFromItsCheckpoint) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor yielding([](const json& j, int attempt) {
    if (attempt > 2) return test::fake_ok(j, attempt);
    FakeOutcome o;
    o.exit_code = 5;
    o.result = json{{"status", "yielded"}, {"message", "SIGUSR1"}};
    o.files["checkpoint-yield.bin"] = "state";
    return o;
  });
  h.run(yielding);
  ASSERT_EQ(yielding.launched.size(), 3u);
  EXPECT_FALSE(yielding.launched[0]["protocol"].contains("start"));
  for (int i : {1, 2}) {
    const json& start = yielding.launched[i]["protocol"]["start"];
    EXPECT_EQ(start["kind"], "checkpoint");
    EXPECT_NE(
        start["path"].get<std::string>().find(fmt::format("attempt-{}/checkpoint-yield.bin", i)),
        std::string::npos)
        << start.dump();
  }
  EXPECT_EQ(h.text("SELECT state FROM jobs"), "done");
  EXPECT_EQ(h.scalar("SELECT failures FROM jobs"), 0);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE state='yielded'"), 2);
  EXPECT_NE(h.text("SELECT resume_from FROM attempts WHERE number=3")
                .find("attempt-2/checkpoint-yield.bin"),
            std::string::npos);
  // The job itself is unchanged: the resume lives in the attempt's job file only.
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs WHERE json_extract(spec, '$.protocol.start') "
                     "IS NOT NULL"),
            0);
}

TEST(Scheduler, RetryLimitThenFailedWithReason) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor broken([](const json&, int) {
    FakeOutcome o;
    o.exit_code = 4;
    o.result = json{{"status", "error"}, {"message", "segfault in neighbour list"}};
    return o;
  });
  auto s = h.run(broken);
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_failed, 1);
  EXPECT_EQ(broken.launched.size(), 3u);  // max_attempts
  EXPECT_EQ(h.text("SELECT state FROM jobs"), "failed");
  EXPECT_EQ(h.text("SELECT failure_reason FROM jobs"),
            "internal_error: segfault in neighbour list");
}

TEST(Scheduler, UnstableIsNotRetriedBlindly) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor exec([](const json&, int) {
    FakeOutcome o;
    o.exit_code = 3;
    o.result = json{{"status", "unstable"}, {"message", "NaN at step 1234"}};
    return o;
  });
  h.run(exec);
  EXPECT_EQ(exec.launched.size(), 1u);
  EXPECT_EQ(h.text("SELECT failure_reason FROM jobs"), "unstable: NaN at step 1234");
  EXPECT_EQ(h.text("SELECT status FROM results"), "unstable");
}

TEST(Scheduler, BadInputFailsAtOnce) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor exec([](const json&, int) {
    FakeOutcome o;
    o.exit_code = 2;
    o.result = json{{"status", "error"}, {"message", "scene.force_law: \"x\": unknown"}};
    return o;
  });
  h.run(exec);
  EXPECT_EQ(exec.launched.size(), 1u);
  EXPECT_EQ(h.text("SELECT failure_reason FROM jobs").rfind("bad_input", 0), 0u);
}

TEST(Scheduler, CorruptResultIsNeverIngested) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor exec([](const json& j, int attempt) {
    if (attempt > 1) return test::fake_ok(j, attempt);
    FakeOutcome o;
    o.raw_result = "{\"status\": \"converged\", \"phi\": 0.6, \"pres";
    return o;
  });
  h.run(exec);
  EXPECT_EQ(h.text("SELECT reason FROM attempts WHERE number=1"), "corrupt_result");
  EXPECT_EQ(h.scalar("SELECT attempt_id FROM results"),
            h.scalar("SELECT id FROM attempts WHERE number=2"));
}

// A Slurm job on record is not "lost" to a local run: that would run the job twice.
TEST(Scheduler, AttemptsOfAnotherBatchExecutorAreNotRequeued) {
  Harness h(grid_study({0.6}, {0.01}));
  FakeExecutor first(test::fake_ok);
  h.run(first);
  // As a dead orchestrator would leave it: an attempt running on Slurm.
  Statement(*h.db,
            "INSERT INTO attempts(job_id, number, executor, external_id, work_dir, state,"
            " started_at, heartbeat_at) SELECT id, 2, 'slurm', '12_0', '/nowhere', 'running',"
            " '2026-01-01T00:00:00Z', '2026-01-01T00:00:00Z' FROM jobs")
      .run();
  FakeExecutor again(test::fake_ok);
  try {
    h.run(again);
    ADD_FAILURE() << "expected ExecutorMismatch";
  } catch (const ExecutorMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("--executor slurm"), std::string::npos) << e.what();
  }
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE state='running'"), 1);
  EXPECT_TRUE(again.launched.empty());
}

TEST(Scheduler, TimedOutAttemptsAreKilledAndRetried) {
  json s = grid_study({0.6}, {0.01});
  s["execution"]["timeout_s"] = 3;
  s["execution"]["max_attempts"] = 2;
  Harness h(s);
  FakeExecutor exec([](const json&, int) {
    FakeOutcome o;
    o.never_ends = true;
    return o;
  });
  h.run(exec);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE reason='timed_out'"), 2);
  EXPECT_EQ(h.text("SELECT failure_reason FROM jobs").rfind("timed_out", 0), 0u);
}

TEST(Scheduler, StaleRunningJobsAreRequeuedWithTheNextAttempt) {
  Harness h(grid_study({0.6, 0.61, 0.62, 0.63}, {0.01}));
  FakeExecutor first(phi_060_ends_first);
  auto o = h.options(3);
  o.host = "dead-host";
  // Dies with three attempts running: the waiting fourth job took the first one's slot before
  // that result was handled.
  o.stop_dead_after = test::after(1);
  h.run(first, o);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts WHERE state='running'"), 3);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs WHERE state='running'"), 3);

  h.reopen();
  FakeExecutor second(test::fake_ok);
  auto o2 = h.options(3);
  o2.stale_after_s = 0;  // dead-host's heartbeat is stale
  auto s = h.run(second, o2);
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_done, 4);
  EXPECT_EQ(
      h.scalar("SELECT COUNT(*) FROM attempts WHERE state='lost' AND reason='orchestrator_died'"),
      3);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM sessions WHERE end_reason='died'"), 1);
  std::multiset<int> numbers(second.launched_attempt_numbers.begin(),
                             second.launched_attempt_numbers.end());
  EXPECT_EQ(numbers, (std::multiset<int>{2, 2, 2}));
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs WHERE failures > 0"), 0);  // lost is not a failure
}

// A waiting job takes the freed slot before the result that freed it is ingested, so that
// the ingestion overlaps the next run rather than holding the slot.
TEST(Scheduler, AWaitingJobStartsBeforeTheFinishedResultIsIngested) {
  Harness h(grid_study({0.6, 0.61, 0.62, 0.63}, {0.01}));
  FakeExecutor ex(phi_060_ends_first);
  auto s = h.run(ex, h.options(3));
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.jobs_done, 4);
  auto first_event = [&](const char* kind, double phi) {
    return h.scalar(fmt::format(
        "SELECT MIN(e.id) FROM events e JOIN jobs j ON j.id = e.job_id WHERE e.kind = '{}'"
        " AND json_extract(j.spec, '$.protocol.phi') = {}",
        kind, phi));
  };
  EXPECT_LT(first_event("attempt.launched", 0.63), first_event("result.ingested", 0.6));
}

TEST(Scheduler, OrphanThatFinishedIsIngestedNotRerun) {
  Harness h(grid_study({0.6, 0.61}, {0.01}));
  FakeExecutor first(phi_060_ends_first);
  auto o = h.options(2);
  o.host = "dead-host";
  o.stop_dead_after = test::after(1);
  h.run(first, o);
  std::string running_hash = h.text("SELECT j.hash FROM jobs j WHERE state='running'");
  ASSERT_FALSE(running_hash.empty());
  // The orphan finishes while nobody watches: its result is written in its directory.
  std::filesystem::path dir = h.text("SELECT work_dir FROM attempts WHERE state='running'");
  json job = json::parse(std::ifstream(dir / "job.json"));
  std::ofstream(dir / "result.json") << test::fake_result(job).dump();

  h.reopen();
  FakeExecutor second(test::fake_ok);
  auto o2 = h.options(2);
  o2.stale_after_s = 0;
  h.run(second, o2);
  EXPECT_TRUE(second.launched.empty());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.recovered'"), 1);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs WHERE state='done'"), 2);
}

TEST(Scheduler, LiveProcessIsAdoptedNotRerun) {
  Harness h(grid_study({0.6, 0.61}, {0.01}));
  FakeExecutor first(phi_060_ends_first);
  auto o = h.options(2);
  o.host = "dead-host";
  o.stop_dead_after = test::after(1);
  h.run(first, o);
  std::string hash = h.text("SELECT hash FROM jobs WHERE state='running'");
  h.reopen();
  FakeExecutor second(test::fake_ok);
  second.alive_hashes.insert(hash);
  auto o2 = h.options(2);
  o2.stale_after_s = 0;
  h.run(second, o2);
  EXPECT_EQ(second.reattached, 1);
  EXPECT_TRUE(second.launched.empty());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.reattached'"), 1);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs WHERE state='done'"), 2);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM attempts"), 2);
  EXPECT_TRUE(h.scalar("SELECT exit_code IS NULL FROM attempts WHERE number=1 AND session_id=2"));
}

TEST(Scheduler, ALiveOrchestratorElsewhereIsRespected) {
  Harness h(grid_study({0.6, 0.61}, {0.01}));
  // A session on another host with a fresh heartbeat.
  h.db->exec(
      "INSERT INTO sessions(host, pid, command, executor, slots, started_at, heartbeat_at)"
      " VALUES ('other-host', 77, 'jamlab run', 'local', 1, strftime('%Y-%m-%dT%H:%M:%fZ','now'),"
      " strftime('%Y-%m-%dT%H:%M:%fZ','now'))");
  FakeExecutor exec(test::fake_ok);
  EXPECT_THROW(h.run(exec), DatabaseBusy);
  EXPECT_TRUE(exec.launched.empty());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs"), 0);
}

// Another host's session is alive until its heartbeat is stale_after_s old, by the clock the
// scheduler is given: one second before, the run is refused; one second after, it goes ahead.
TEST(Scheduler, AnotherHostsSessionDiesWhenItsHeartbeatIsStale) {
  Harness h(grid_study({0.6, 0.61}, {0.01}));
  h.db->exec(
      "INSERT INTO sessions(host, pid, command, executor, slots, started_at, heartbeat_at)"
      " VALUES ('other-host', 77, 'jamlab run', 'local', 1, strftime('%Y-%m-%dT%H:%M:%fZ','now'),"
      " strftime('%Y-%m-%dT%H:%M:%fZ','now'))");
  test::ManualClock clock;
  SchedulerOptions o = h.options();
  o.clock = &clock;
  o.stale_after_s = 600;
  FakeExecutor exec(test::fake_ok);
  clock.advance(599);
  EXPECT_THROW(h.run(exec, o), DatabaseBusy);
  EXPECT_TRUE(exec.launched.empty());
  clock.advance(2);
  EXPECT_TRUE(h.run(exec, o).finished);
  EXPECT_EQ(exec.launched.size(), 2u);
}

TEST(Scheduler, InterruptedAndResumedEqualsUninterrupted) {
  Harness whole(test::small_study(true));
  FakeExecutor exec(test::fake_ok);
  whole.run(exec, 2);
  std::string expected = whole.fingerprint();

  for (int crash_at : {1, 3, 7, 15}) {
    Harness parts(test::small_study(true));
    int total = 0;
    for (int session = 0; session < 50; ++session) {
      FakeExecutor e([](const json& j, int a) {
        auto o = test::fake_ok(j, a);
        o.ticks = 1 + static_cast<int>(j["protocol"].value("phi", 0.0) * 1000) % 3;
        return o;
      });
      auto o = parts.options(2);
      o.host = fmt::format("host-{}", session);
      o.stale_after_s = 0;
      o.stop_dead_after = test::after(crash_at);
      auto s = parts.run(e, o);
      total += s.handled;
      parts.reopen();
      if (s.finished) break;
    }
    EXPECT_EQ(parts.scalar("SELECT COUNT(*) FROM jobs WHERE state IN ('pending', 'running')"), 0);
    if (crash_at == 1) {
      EXPECT_GT(parts.scalar("SELECT COUNT(*) FROM attempts WHERE state='lost'"), 0);
    }
    EXPECT_EQ(parts.fingerprint(), expected) << "crashing every " << crash_at << " events";
  }
}

TEST(Scheduler, ChangedStudyIsRefusedOrANewVersion) {
  json s = grid_study({0.6}, {0.01});
  Harness h(s);
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  json changed = grid_study({0.6, 0.65}, {0.01});
  Study st = parse_study(changed);
  FakeExecutor e2(test::fake_ok);
  {
    Scheduler sched(*h.db, st, e2, h.options());
    try {
      sched.run();
      FAIL() << "expected a refusal";
    } catch (const StudyConflict& e) {
      EXPECT_NE(std::string(e.what()).find("stages[0].axes.protocol.phi"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("--new-version"), std::string::npos);
    }
  }
  EXPECT_TRUE(e2.launched.empty());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM studies"), 1);
  h.reopen();
  auto o = h.options();
  o.allow_new_version = true;
  Scheduler sched(*h.db, st, e2, o);
  sched.run();
  EXPECT_EQ(h.scalar("SELECT MAX(version) FROM studies"), 2);
  EXPECT_EQ(e2.launched.size(), 1u);  // phi 0.6 is reused from version 1
}

TEST(Scheduler, EditingTheDescriptionIsNotAChange) {
  json s = grid_study({0.6}, {0.01});
  Harness h(s);
  FakeExecutor exec(test::fake_ok);
  h.run(exec);
  s["description"] = "now with prose";
  Study st = parse_study(s);
  FakeExecutor again(test::fake_ok);
  Scheduler sched(*h.db, st, again, h.options());
  EXPECT_NO_THROW(sched.run());
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM studies"), 1);
  EXPECT_TRUE(again.launched.empty());
}

TEST(Scheduler, DryRunRecordsNothing) {
  Harness h(test::small_study(true));
  std::ostringstream out;
  DryRunExecutor dry("/path/to/jamlab-worker", out);
  Scheduler s(*h.db, h.study, dry, h.options());
  int n = s.plan();
  EXPECT_EQ(n, 4 + 6);  // lo and hi of both bisections, the whole grid
  EXPECT_NE(out.str().find("/path/to/jamlab-worker run"), std::string::npos);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM jobs"), 0);
  EXPECT_EQ(h.scalar("SELECT COUNT(*) FROM studies"), 0);
}

}  // namespace
}  // namespace jamlab::orch
