// Numerical faults with the real worker on 32 droplets: a time step far too large and a
// compression far too fast end `unstable` with their cause; the study records them (not
// retried: the same job would blow up the same way), goes on with the others, and no NaN or
// infinity reaches any table.
#include <gtest/gtest.h>

#include "reliability_support.hpp"

namespace jamlab::orch::rel {
namespace {

TEST(Reliability, BlownUpRunsEndUnstableWithTheirCauseAndNoNaNIsStored) {
  fs::path worker = test::bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " is not built";
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({
    "name": "numerics", "seed": 4,
    "base": {"scene": {"material": "silicone_droplets", "force_law": "emulsion_linear",
                       "friction": 0, "n": 32},
             "protocol": {"rate": 0.05, "relax": {"window": 200, "max_steps": 2000}}},
    "execution": {"max_attempts": 3, "timeout_s": 300},
    "stages": [{"name": "g", "kind": "grid",
      "cases": [{"protocol.dt_fraction": 0.1}, {"protocol.dt_fraction": 5},
                {"protocol.rate": 200}],
      "axes": {"protocol.phi": [0.5, 0.66]}}]})";
  const fs::path db = dir / "n.db";
  int rc = run({jamlab(), "run", (dir / "study.json").string(), "--db", db.string(), "--jobs", "2"},
               dir / "log");
  EXPECT_EQ(rc, 4) << "finished with failed (unstable) jobs\n" << slurp(dir / "log");
  Reader r(db);
  auto rows = r.rows(
      "SELECT json_extract(j.spec, '$.protocol.dt_fraction'), json_extract(j.spec, "
      "'$.protocol.rate'), j.state, j.attempts, res.status, res.message FROM jobs j LEFT JOIN "
      "results res ON res.job_id=j.id ORDER BY j.id");
  ASSERT_EQ(rows.size(), 6u) << join(rows);
  int unstable = 0;
  for (const auto& row : rows) {
    SCOPED_TRACE(row);
    if (row.rfind("0.10000000000000001|0.050000000000000003|", 0) == 0) {
      // Converged or not within the short relaxation: either way a result, not a failure.
      EXPECT_NE(row.find("|done|1|"), std::string::npos);
      continue;
    }
    ++unstable;
    EXPECT_NE(row.find("|failed|1|unstable|"), std::string::npos) << "not retried, recorded";
    if (row.rfind("5|", 0) == 0)
      EXPECT_NE(row.find("reduce protocol.dt_fraction"), std::string::npos);
    else
      EXPECT_NE(row.find("lower protocol.rate"), std::string::npos);
  }
  EXPECT_EQ(unstable, 4);
  EXPECT_EQ(r.scalar("SELECT COUNT(*) FROM jobs WHERE state='failed' AND failure_reason LIKE "
                     "'unstable: %at step%'"),
            4);
  auto bad = non_finite_values(db);
  EXPECT_TRUE(bad.empty()) << join(bad);
  std::printf(
      "[reliability] numerical faults injected: 2 dt far too large, 2 compression far too fast: "
      "%d ended unstable with the cause recorded; non-finite values in the database: %zu\n",
      unstable, bad.size());
}

}  // namespace
}  // namespace jamlab::orch::rel
