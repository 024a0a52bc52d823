#pragma once
// What an ended attempt means for its job, from the exit code (docs/worker-contract.md) and
// the result file. Pure, so every combination is testable.
#include <optional>
#include <string>

#include "contract/worker_result.hpp"
#include "exec/executor.hpp"

namespace jamlab::orch {

struct Verdict {
  std::string attempt_state;  // succeeded, failed, yielded
  std::string reason;         // ok, bad_input, unstable, internal_error, crashed, timed_out,
                              // corrupt_result, hung, yielded
  bool ingest = false;        // store the result file (done jobs, and unstable runs)
  bool job_done = false;
  bool permanent = false;  // fail the job now: retrying would give the same answer
  bool counts = false;     // counts against the retry limit
  std::string message;
};

using contract::ResultProblem;
using contract::WorkerResult;

Verdict judge_attempt(const Completion& c, const std::variant<WorkerResult, ResultProblem>& result);

}  // namespace jamlab::orch
