// The Slurm executor against a scripted command runner: what it submits, how it reads the
// queue, how it re-attaches. No Slurm needed (the real one is in test_slurm.cpp).
#include <gtest/gtest.h>

#include <deque>
#include <fstream>

#include "exec/slurm_executor.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

class ScriptedRunner : public CommandRunner {
 public:
  // Answers by command name, in order; the last answer repeats.
  std::map<std::string, std::deque<CommandResult>> answers;
  std::vector<std::vector<std::string>>* calls;
  explicit ScriptedRunner(std::vector<std::vector<std::string>>* log) : calls(log) {}
  CommandResult run(const std::vector<std::string>& argv) override {
    calls->push_back(argv);
    auto& q = answers[argv[0]];
    if (q.empty()) return {1, "", argv[0] + ": not scripted"};
    CommandResult r = q.front();
    if (q.size() > 1) q.pop_front();
    return r;
  }
};

struct Fixture {
  test::TempDir dir;
  std::vector<std::vector<std::string>> calls;
  ScriptedRunner* runner = nullptr;
  std::unique_ptr<SlurmExecutor> exec;
  explicit Fixture(int array_limit = 2) {
    auto r = std::make_unique<ScriptedRunner>(&calls);
    runner = r.get();
    SlurmExecutorOptions o;
    o.worker = "/opt/jamlab-worker";
    o.script_dir = dir / "slurm";
    o.poll_s = 0;
    o.unknown_timeout_s = 0;
    o.submit_retry_s = 0;
    o.slurm.array_limit = array_limit;
    o.slurm.partition = "short";
    exec = std::make_unique<SlurmExecutor>(o, std::move(r));
  }
  LaunchRequest request(int id) {
    LaunchRequest r;
    r.attempt_id = id;
    r.work_dir = dir / ("a" + std::to_string(id));
    r.job_file = r.work_dir / "job.json";
    std::filesystem::create_directories(r.work_dir);
    return r;
  }
};

TEST(SlurmExecutorScripted, ReadyAttemptsGoOutAsOneThrottledArray) {
  Fixture f;
  f.runner->answers["sbatch"] = {{0, "77\n", ""}};
  for (int i = 1; i <= 3; ++i) EXPECT_TRUE(f.exec->launch(f.request(i)).deferred);
  EXPECT_EQ(f.exec->running(), 3);
  auto launched = f.exec->flush();
  ASSERT_EQ(launched.size(), 3u);
  EXPECT_EQ(launched[2].second.external_id, "77_2");
  EXPECT_EQ(launched[2].second.array_index, 2);
  ASSERT_EQ(f.exec->submissions.size(), 1u);
  const auto& argv = f.exec->submissions[0];
  EXPECT_NE(std::find(argv.begin(), argv.end(), "--array=0-2%2"), argv.end());
  EXPECT_NE(std::find(argv.begin(), argv.end(), "--partition=short"), argv.end());
  EXPECT_TRUE(std::filesystem::exists(f.dir / "a2" / "slurm-submission"));

  f.runner->answers["scontrol"] = {
      {0,
       "JobId=78 ArrayJobId=77 ArrayTaskId=0 JobState=COMPLETED Reason=None ExitCode=0:0\n"
       "JobId=79 ArrayJobId=77 ArrayTaskId=1 JobState=FAILED Reason=NonZeroExitCode ExitCode=3:0\n"
       "JobId=77 ArrayJobId=77 ArrayTaskId=2 JobState=RUNNING Reason=None ExitCode=0:0\n",
       ""}};
  auto done = f.exec->wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].batch_state, "COMPLETED");
  EXPECT_EQ(done[1].batch_state, "FAILED");
  EXPECT_EQ(done[1].exit_code, 3);
  EXPECT_EQ(f.exec->running(), 1);

  // Gone from scontrol (MinJobAge), no accounting, not in the completion log, no result: it
  // stays unknown until the timeout, then fails as unknown, never done.
  f.runner->answers["scontrol"] = {{1, "", "slurm_load_jobs error: Invalid job id specified"}};
  f.runner->answers["sacct"] = {{1, "", "Slurm accounting storage is disabled"}};
  done = f.exec->wait(std::chrono::milliseconds(0));
  if (done.empty()) done = f.exec->wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].batch_state, "unknown");
}

TEST(SlurmExecutorScripted, ForgottenJobSettledByJobcompOrResultFile) {
  Fixture f;
  f.runner->answers["sbatch"] = {{0, "90\n", ""}};
  f.exec->launch(f.request(1));
  auto launched = f.exec->flush();
  ASSERT_EQ(launched.size(), 1u);
  EXPECT_EQ(launched[0].second.external_id, "90");  // alone: no array
  EXPECT_FALSE(launched[0].second.array_index);
  f.runner->answers["scontrol"] = {{1, "", "Invalid job id specified"}};
  f.runner->answers["sacct"] = {{1, "", "disabled"}, {0, "90|TIMEOUT|0:15\n", ""}};
  auto done = f.exec->wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].batch_state, "TIMEOUT");
  EXPECT_EQ(done[0].signal, 15);
  // sacct -c was asked after plain sacct failed.
  bool asked_jobcomp = false;
  for (const auto& c : f.calls)
    if (c[0] == "sacct" && c.size() > 1 && c[1] == "-c") asked_jobcomp = true;
  EXPECT_TRUE(asked_jobcomp);

  // A re-attached job nobody knows, whose result file is there: done by its result.
  AttemptRecord rec;
  rec.attempt_id = 2;
  rec.executor = "slurm";
  rec.external_id = "91_4";
  rec.work_dir = f.dir / "a2";
  std::filesystem::create_directories(rec.work_dir);
  std::ofstream(rec.work_dir / "result.json") << R"({"status": "converged", "phi": 0.6})";
  EXPECT_EQ(f.exec->reattach(rec), Reattach::adopted);
  f.runner->answers["sacct"] = {{1, "", "disabled"}};
  done = f.exec->wait(std::chrono::milliseconds(0));
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].batch_state, "unknown");
  EXPECT_NE(done[0].message.find("result file settles it"), std::string::npos);
}

TEST(SlurmExecutorScripted, SubmissionNeverRecordedIsFoundByName) {
  Fixture f;
  AttemptRecord rec;
  rec.attempt_id = 5;
  rec.executor = "slurm";
  rec.work_dir = f.dir / "a5";
  std::filesystem::create_directories(rec.work_dir);
  EXPECT_EQ(f.exec->reattach(rec), Reattach::gone);  // never submitted
  std::ofstream(rec.work_dir / "slurm-submission") << "jamlab-x-123 3\n";
  f.runner->answers["squeue"] = {{0, "120\n", ""}};
  EXPECT_EQ(f.exec->reattach(rec), Reattach::adopted);
  auto info = f.exec->found_launch(5);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->external_id, "120_3");
  EXPECT_EQ(f.calls.back()[0], "squeue");
  // Local attempts are not Slurm's.
  rec.executor = "local";
  EXPECT_EQ(f.exec->reattach(rec), Reattach::gone);
}

TEST(SlurmExecutorScripted, RefusedSubmissionIsTriedAgainThenStops) {
  Fixture f;
  f.runner->answers["sbatch"] = {{1, "", "sbatch: error: invalid partition specified: short"}};
  f.runner->answers["squeue"] = {{0, "", ""}};  // and it did not go in
  f.exec->launch(f.request(1));
  try {
    f.exec->flush();
    ADD_FAILURE() << "expected SlurmSubmitError";
  } catch (const SlurmSubmitError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid partition"), std::string::npos) << e.what();
  }
  EXPECT_EQ(f.exec->submissions.size(), 3u);
}

TEST(SlurmExecutorScripted, SbatchThatTimedOutAfterSubmittingIsNotRepeated) {
  Fixture f;
  f.runner->answers["sbatch"] = {{124, "", ""}};
  f.runner->answers["squeue"] = {{0, "301\n", ""}};
  f.exec->launch(f.request(1));
  f.exec->launch(f.request(2));
  auto launched = f.exec->flush();
  ASSERT_EQ(launched.size(), 2u);
  EXPECT_EQ(launched[1].second.external_id, "301_1");
  EXPECT_EQ(f.exec->submissions.size(), 1u);
}

}  // namespace
}  // namespace jamlab::orch
