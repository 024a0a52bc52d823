// Reading Slurm's output and building its command lines, on text captured from Slurm 22.05
// (Debian 12): runs where no Slurm is installed.
#include <gtest/gtest.h>

#include "exec/attempt_verdict.hpp"
#include "exec/batch_script.hpp"
#include "exec/slurm_commands.hpp"
#include "exec/slurm_state.hpp"
#include "study/slurm_settings.hpp"

namespace jamlab::orch {
namespace {

// `scontrol show job -o 1` while a 4-task array throttled to 2 runs (trimmed lines).
const char* kArrayRunning =
    "JobId=2 ArrayJobId=1 ArrayTaskId=0 ArrayTaskThrottle=2 JobName=t.sh UserId=root(0) "
    "JobState=RUNNING Reason=None Dependency=(null) ExitCode=0:0 RunTime=00:00:00 "
    "Command=/tmp/slurm try/t.sh WorkDir=/tmp/slurm-try\n"
    "JobId=3 ArrayJobId=1 ArrayTaskId=1 ArrayTaskThrottle=2 JobName=t.sh JobState=RUNNING "
    "Reason=None ExitCode=0:0\n"
    "JobId=1 ArrayJobId=1 ArrayTaskId=2-3%2 ArrayTaskThrottle=2 JobName=t.sh JobState=PENDING "
    "Reason=JobArrayTaskLimit ExitCode=0:0 TRES=cpu=1,mem=21694M,node=1,billing=1\n";

TEST(SlurmText, ScontrolArrayWithPendingRemainder) {
  auto jobs = parse_scontrol_jobs(kArrayRunning);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].job_id, "1");
  EXPECT_EQ(jobs[0].raw_job_id, "2");
  EXPECT_EQ(jobs[0].tasks, std::vector<int>{0});
  EXPECT_EQ(jobs[0].state, "RUNNING");
  EXPECT_EQ(jobs[0].exit_code, 0);
  EXPECT_EQ(jobs[2].tasks, (std::vector<int>{2, 3}));
  EXPECT_EQ(jobs[2].state, "PENDING");
  EXPECT_EQ(jobs[2].reason, "JobArrayTaskLimit");
  EXPECT_EQ(slurm_phase(jobs[2].state), SlurmPhase::waiting);
}

TEST(SlurmText, ScontrolEndedJobs) {
  auto jobs = parse_scontrol_jobs(
      "JobId=4 ArrayJobId=1 ArrayTaskId=2 JobState=FAILED Reason=NonZeroExitCode ExitCode=3:0\n"
      "JobId=5 JobName=wrap JobState=CANCELLED Reason=None ExitCode=0:15\n"
      "JobId=6 JobName=wrap JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15\n");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].exit_code, 3);
  EXPECT_FALSE(jobs[0].signal);
  EXPECT_EQ(jobs[1].job_id, "5");
  EXPECT_TRUE(jobs[1].tasks.empty());
  EXPECT_FALSE(jobs[1].exit_code);
  EXPECT_EQ(jobs[1].signal, 15);
  EXPECT_EQ(jobs[2].state, "TIMEOUT");
  for (const auto& j : jobs) EXPECT_EQ(slurm_phase(j.state), SlurmPhase::terminal);
}

TEST(SlurmText, SacctAndJobcomp) {
  auto jobs = parse_sacct(
      "12_3|COMPLETED|0:0\n12_3.batch|COMPLETED|0:0\n12_[4-5%2]|PENDING|0:0\n"
      "13|CANCELLED by 0|0:15\n14|OUT_OF_MEMORY|0:125\n15|NODE_FAIL|1:0\n");
  ASSERT_EQ(jobs.size(), 5u);
  EXPECT_EQ(jobs[0].job_id, "12");
  EXPECT_EQ(jobs[0].tasks, std::vector<int>{3});
  EXPECT_EQ(jobs[1].tasks, (std::vector<int>{4, 5}));
  EXPECT_EQ(jobs[2].state, "CANCELLED");
  EXPECT_EQ(jobs[3].state, "OUT_OF_MEMORY");
  EXPECT_EQ(jobs[4].exit_code, 1);
}

TEST(SlurmText, SbatchIdsAndTimes) {
  EXPECT_EQ(parse_sbatch_output("1234\n"), "1234");
  EXPECT_EQ(parse_sbatch_output("1234;cluster\n"), "1234");
  EXPECT_THROW(parse_sbatch_output("sbatch: error: invalid partition"), std::invalid_argument);
  EXPECT_EQ(parse_external_id("12_3").second, 3);
  EXPECT_EQ(parse_external_id("12").first, "12");
  EXPECT_THROW(parse_external_id("x_1"), std::invalid_argument);
  EXPECT_EQ(slurm_external_id("12", 3), "12_3");
  EXPECT_DOUBLE_EQ(parse_slurm_time_s("1"), 60);
  EXPECT_DOUBLE_EQ(parse_slurm_time_s("1:30"), 90);
  EXPECT_DOUBLE_EQ(parse_slurm_time_s("2:00:00"), 7200);
  EXPECT_DOUBLE_EQ(parse_slurm_time_s("1-2"), 93600);
  EXPECT_DOUBLE_EQ(parse_slurm_time_s("1-0:0:30"), 86430);
  EXPECT_THROW(parse_slurm_time_s("two hours"), std::invalid_argument);
  EXPECT_EQ(parse_task_list("1,3,7-9%2"), (std::vector<int>{1, 3, 7, 8, 9}));
}

TEST(SlurmText, SbatchCommandLine) {
  SbatchRequest r;
  r.job_name = "jamlab-x-1";
  r.script = "/shared/x.sh";
  r.chdir = "/shared";
  r.output = "/shared/x-%a.out";
  r.tasks = 5;
  r.array_limit = 2;
  r.cpus_per_task = 4;
  r.signal_lead_s = 120;
  r.partition = "short";
  r.time_limit = "1:00:00";
  r.extra = {"--account=phys"};
  std::vector<std::string> want = {"sbatch",
                                   "--parsable",
                                   "--job-name=jamlab-x-1",
                                   "--chdir=/shared",
                                   "--output=/shared/x-%a.out",
                                   "--cpus-per-task=4",
                                   "--array=0-4%2",
                                   "--signal=B:USR1@120",
                                   "--no-requeue",
                                   "--partition=short",
                                   "--time=1:00:00",
                                   "--account=phys",
                                   "/shared/x.sh"};
  EXPECT_EQ(sbatch_argv(r), want);
  r.tasks = 1;
  auto single = sbatch_argv(r);
  for (const auto& a : single) EXPECT_EQ(a.rfind("--array", 0), std::string::npos) << a;
}

TEST(SlurmText, BatchScriptForwardsUsr1) {
  std::string s = batch_script_text("/opt/jamlab-worker", "/shared/m.tsv", 2, "sbatch ...");
  EXPECT_NE(s.find("trap 'kill -USR1 \"$pid\""), std::string::npos) << s;
  EXPECT_NE(s.find("--threads 2"), std::string::npos) << s;
  EXPECT_NE(s.find("SLURM_ARRAY_TASK_ID:-0"), std::string::npos) << s;
  EXPECT_EQ(manifest_text({{"/a", "/a/job.json"}}), "/a\t/a/job.json\n");
  EXPECT_THROW(manifest_text({{"/a\tb", "/a/job.json"}}), std::invalid_argument);
}

Completion slurm_end(const std::string& state, std::optional<int> code, std::optional<int> sig) {
  Completion c;
  c.attempt_id = 1;
  c.batch_state = state;
  c.exit_code = code;
  c.signal = sig;
  c.message = "Slurm job 1_0 " + state;
  return c;
}

contract::WorkerResult converged() {
  return std::get<contract::WorkerResult>(
      contract::parse_worker_result(R"({"status": "converged", "phi": 0.64})"));
}

TEST(SlurmVerdict, EveryTerminalState) {
  ResultProblem none{"missing"};
  auto ok = judge_attempt(slurm_end("COMPLETED", 0, std::nullopt), converged());
  EXPECT_EQ(ok.attempt_state, "succeeded");
  EXPECT_TRUE(ok.job_done);
  // COMPLETED without a valid result is not done.
  EXPECT_EQ(judge_attempt(slurm_end("COMPLETED", 0, std::nullopt), none).reason, "corrupt_result");
  // The worker contract's codes say more than FAILED: exit 3 is unstable, not retried.
  auto unstable = judge_attempt(slurm_end("FAILED", 3, std::nullopt), none);
  EXPECT_EQ(unstable.reason, "unstable");
  EXPECT_TRUE(unstable.permanent);
  auto failed = judge_attempt(slurm_end("FAILED", 1, std::nullopt), none);
  EXPECT_EQ(failed.reason, "FAILED");
  EXPECT_FALSE(failed.permanent);
  EXPECT_EQ(judge_attempt(slurm_end("FAILED", 5, std::nullopt), none).attempt_state, "yielded");
  for (const char* s : {"CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "BOOT_FAIL"}) {
    auto v = judge_attempt(slurm_end(s, std::nullopt, 15), converged());
    EXPECT_EQ(v.attempt_state, "failed") << s;
    EXPECT_EQ(v.reason, s);
    EXPECT_FALSE(v.permanent) << s;  // retried within max_attempts
    EXPECT_TRUE(v.counts) << s;
  }
  // A job Slurm forgot: its result file decides, and without one it is never done.
  EXPECT_TRUE(
      judge_attempt(slurm_end("unknown", std::nullopt, std::nullopt), converged()).job_done);
  EXPECT_EQ(judge_attempt(slurm_end("unknown", std::nullopt, std::nullopt), none).reason,
            "unknown");
  // Killed after it had checkpointed: the result file says yielded.
  auto y = contract::parse_worker_result(R"({"status": "yielded"})");
  EXPECT_EQ(judge_attempt(slurm_end("TIMEOUT", std::nullopt, 15), y).attempt_state, "yielded");
}

}  // namespace
}  // namespace jamlab::orch
