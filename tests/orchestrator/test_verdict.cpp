#include <gtest/gtest.h>

#include "exec/attempt_verdict.hpp"

namespace jamlab::orch {
namespace {

std::variant<contract::WorkerResult, contract::ResultProblem> result(const std::string& status) {
  nlohmann::json j = {
      {"status", status}, {"phi", 0.64}, {"pressure", 1.0}, {"z", 6.0}, {"message", "why"}};
  return contract::parse_worker_result(j.dump());
}
const std::variant<contract::WorkerResult, contract::ResultProblem> kMissing =
    ResultProblem{"missing"};

Completion exited(int code) {
  Completion c;
  c.exit_code = code;
  return c;
}

TEST(ResultFile, CorruptFilesAreRejected) {
  EXPECT_TRUE(
      std::holds_alternative<ResultProblem>(contract::parse_worker_result("{\"status\": \"conv")));
  EXPECT_TRUE(std::holds_alternative<ResultProblem>(contract::parse_worker_result("[]")));
  EXPECT_TRUE(
      std::holds_alternative<ResultProblem>(contract::parse_worker_result("{\"phi\": 0.6}")));
  EXPECT_TRUE(std::holds_alternative<ResultProblem>(
      contract::parse_worker_result("{\"status\": \"great\"}")));
  EXPECT_TRUE(std::holds_alternative<ResultProblem>(contract::parse_worker_result(
      R"({"status": "converged", "phi": "x", "pressure": 1, "z": 6})")));
  EXPECT_TRUE(std::holds_alternative<ResultProblem>(
      contract::parse_worker_result(R"({"status": "converged", "pressure": 1, "z": 6})")));
  EXPECT_TRUE(std::holds_alternative<contract::WorkerResult>(contract::parse_worker_result(
      R"({"status": "converged", "phi": 0.6, "pressure": 0, "z": null})")));
  EXPECT_TRUE(std::holds_alternative<contract::WorkerResult>(result("converged")));
  EXPECT_TRUE(std::holds_alternative<contract::WorkerResult>(
      contract::parse_worker_result(R"({"status": "error"})")));
}

TEST(Verdict, ConvergedIsDone) {
  auto v = judge_attempt(exited(0), result("converged"));
  EXPECT_EQ(v.attempt_state, "succeeded");
  EXPECT_TRUE(v.job_done && v.ingest);
  EXPECT_TRUE(judge_attempt(exited(0), result("not_converged")).job_done);
}

TEST(Verdict, UnknownExitCodeTrustsAValidResult) {
  Completion c;  // a re-attached process: no exit status
  EXPECT_TRUE(judge_attempt(c, result("converged")).job_done);
  auto v = judge_attempt(c, kMissing);
  EXPECT_EQ(v.reason, "crashed");
  EXPECT_FALSE(v.permanent);
}

TEST(Verdict, BadInputIsPermanent) {
  auto v = judge_attempt(exited(2), result("error"));
  EXPECT_EQ(v.reason, "bad_input");
  EXPECT_TRUE(v.permanent);
  EXPECT_EQ(v.message, "why");
  EXPECT_TRUE(judge_attempt(exited(2), kMissing).permanent);
}

TEST(Verdict, UnstableIsPermanentAndKept) {
  auto v = judge_attempt(exited(3), result("unstable"));
  EXPECT_EQ(v.reason, "unstable");
  EXPECT_TRUE(v.permanent);
  EXPECT_TRUE(v.ingest);
  EXPECT_FALSE(v.job_done);
}

TEST(Verdict, InternalErrorAndCrashesAreRetried) {
  for (auto v : {judge_attempt(exited(4), result("error")), judge_attempt(exited(4), kMissing),
                 judge_attempt(exited(139), kMissing)}) {
    EXPECT_FALSE(v.permanent);
    EXPECT_TRUE(v.counts);
  }
  Completion sig;
  sig.signal = 9;
  sig.message = "killed by signal 9";
  EXPECT_EQ(judge_attempt(sig, kMissing).reason, "crashed");
}

TEST(Verdict, ExitZeroWithoutResultIsCorrupt) {
  auto v = judge_attempt(exited(0), contract::parse_worker_result("{\"status\": \"conv"));
  EXPECT_EQ(v.reason, "corrupt_result");
  EXPECT_FALSE(v.ingest);
  EXPECT_FALSE(v.permanent);
}

TEST(Verdict, TimeoutIsRetried) {
  Completion c;
  c.timed_out = true;
  auto v = judge_attempt(c, kMissing);
  EXPECT_EQ(v.reason, "timed_out");
  EXPECT_FALSE(v.permanent);
}

TEST(Verdict, YieldedIsNotAFailure) {
  auto v = judge_attempt(exited(5), kMissing);
  EXPECT_EQ(v.attempt_state, "yielded");
  EXPECT_FALSE(v.counts);
}

}  // namespace
}  // namespace jamlab::orch
