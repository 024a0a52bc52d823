// Spare workers (exec/spare_worker.hpp): the local executor hands jobs to a real
// jamlab-worker started ahead of them, and falls back to a process of its own when the spare
// cannot take the job.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <thread>

#include "exec/local_executor.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

fs::path real_worker() {
  return test::bin_dir() / "jamlab-worker";
}

// A small frictionless job of the real worker: a tenth of a second.
LaunchRequest job(const TempDir& dir, std::int64_t id, double phi) {
  LaunchRequest r;
  r.attempt_id = id;
  r.work_dir = dir / fmt::format("a{}", id);
  fs::create_directories(r.work_dir);
  r.job_file = r.work_dir / "job.json";
  std::ofstream(r.job_file) << nlohmann::json{
      {"scene", {{"n", 32}, {"material", "glass_beads"}, {"friction", 0}, {"seed", 11}}},
      {"protocol",
       {{"phi", phi},
        {"rate", 20}}}}.dump(1);
  return r;
}

std::vector<Completion> wait_all(LocalExecutor& e, double seconds = 60) {
  return test::wait_all(e, seconds);
}

nlohmann::json result(const LaunchRequest& r) {
  std::ifstream in(r.work_dir / "result.json");
  return in ? nlohmann::json::parse(in) : nlohmann::json();
}

bool gone(std::int64_t pid) {
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

using test::slurp;

// The second job runs in the spare started with the first, with its own files, and gives the
// bits a worker started for it gives.
TEST(SpareWorker, TheNextJobRunsInTheSpareWithTheSameResult) {
  TempDir dir;
  LocalExecutor e(real_worker(), /*spares=*/true);
  auto first = job(dir, 1, 0.62), second = job(dir, 2, 0.66);
  e.launch(first);
  ASSERT_TRUE(e.spare_pid());
  const std::int64_t spare = *e.spare_pid();
  ASSERT_EQ(wait_all(e).size(), 1u);
  auto info = e.launch(second);
  EXPECT_EQ(info.pid, spare);
  auto done = wait_all(e);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].exit_code, 0) << slurp(second.work_dir / "worker.err");
  EXPECT_NE(slurp(second.work_dir / "worker.err").find("converged"), std::string::npos);

  LocalExecutor fresh(real_worker());
  auto again = job(dir, 3, 0.66);
  fresh.launch(again);
  ASSERT_EQ(wait_all(fresh).size(), 1u);
  const auto a = result(second), b = result(again);
  ASSERT_TRUE(a.is_object() && b.is_object());
  for (const char* k : {"status", "classification", "phi", "pressure", "steps", "contacts"})
    EXPECT_EQ(a[k], b[k]) << k;
}

// A spare started before the environment changed would run with the old one: it is dropped
// (and reaped), and the job gets a process of its own.
TEST(SpareWorker, IsDroppedWhenTheEnvironmentChanged) {
  TempDir dir;
  LocalExecutor e(real_worker(), /*spares=*/true);
  e.launch(job(dir, 1, 0.62));
  ASSERT_TRUE(e.spare_pid());
  const std::int64_t spare = *e.spare_pid();
  ASSERT_EQ(wait_all(e).size(), 1u);
  ::setenv("JAMLAB_SPARE_TEST", "1", 1);
  auto info = e.launch(job(dir, 2, 0.62));
  ::unsetenv("JAMLAB_SPARE_TEST");
  EXPECT_NE(info.pid, spare);
  EXPECT_TRUE(gone(spare));
  auto done = wait_all(e);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].exit_code, 0);
}

// A worker that does not speak the protocol (the script stand-in) ends at once: jobs run as
// before and no more spares are made.
TEST(SpareWorker, AWorkerWithoutSparesRunsJobsAsBefore) {
  TempDir dir;
  LocalExecutor e(test::source_dir() / "tests/orchestrator/fake_worker.sh", /*spares=*/true);
  for (std::int64_t id = 1; id <= 2; ++id) {
    LaunchRequest r;
    r.attempt_id = id;
    r.work_dir = dir / fmt::format("f{}", id);
    fs::create_directories(r.work_dir);
    r.job_file = r.work_dir / "job.json";
    std::ofstream(r.job_file) << nlohmann::json{{"protocol", {{"phi", 0.65}}}}.dump(1);
    e.launch(r);
    auto done = wait_all(e);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_EQ(done[0].exit_code, 0);
    EXPECT_EQ(result(r)["classification"], "jammed");
  }
  EXPECT_FALSE(e.spare_pid());
}

// The executor's end takes its waiting spare with it, and a worker launched from a spare is
// recognised by its files (what re-attaching after an orchestrator crash relies on).
TEST(SpareWorker, IsReapedWithTheExecutorAndItsWorkerIsFoundByItsFiles) {
  TempDir dir;
  std::int64_t spare = 0;
  {
    LocalExecutor e(real_worker(), /*spares=*/true);
    e.launch(job(dir, 1, 0.62));
    ASSERT_EQ(wait_all(e).size(), 1u);
    ASSERT_TRUE(e.spare_pid());
    spare = *e.spare_pid();
    auto long_job = job(dir, 2, 0.62);
    std::ofstream(long_job.job_file) << nlohmann::json{
        {"scene", {{"n", 32}, {"material", "glass_beads"}, {"friction", 0}, {"seed", 11}}},
        {"protocol",
         {{"phi", 0.62}, {"rate", 0.2}}}}.dump(1);  // a hundred times slower
    auto info = e.launch(long_job);
    ASSERT_EQ(info.pid, spare);
    EXPECT_TRUE(test::eventually([&] { return worker_alive(spare, long_job.work_dir); }));
    EXPECT_FALSE(process_alive(spare, long_job.work_dir.string()));  // its command line: no
    EXPECT_FALSE(worker_alive(spare, dir / "a1"));
    EXPECT_EQ(find_worker(long_job.work_dir), std::optional<std::int64_t>(spare));
    e.cancel(2);
    ASSERT_TRUE(e.spare_pid());
    spare = *e.spare_pid();
  }
  EXPECT_TRUE(gone(spare));
}

}  // namespace
}  // namespace jamlab::orch
