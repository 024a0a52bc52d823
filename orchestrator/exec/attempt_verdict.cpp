#include "exec/attempt_verdict.hpp"

#include <fmt/format.h>

#include "contract/exit_code.hpp"

namespace jamlab::orch {

using contract::exit_code_of;
using contract::ExitCode;
using contract::ResultStatus;

Verdict judge_attempt(const Completion& c,
                      const std::variant<WorkerResult, ResultProblem>& result) {
  Verdict v;
  auto fail = [&](std::string reason, bool permanent, std::string message) {
    v.attempt_state = "failed";
    v.reason = std::move(reason);
    v.permanent = permanent;
    v.counts = true;
    v.message = std::move(message);
    return v;
  };
  auto succeed = [&](const std::string& message) {
    v.attempt_state = "succeeded";
    v.reason = "ok";
    v.ingest = true;
    v.job_done = true;
    v.message = message;
    return v;
  };
  if (c.timed_out) return fail("timed_out", false, c.message);
  if (c.hung) return fail("hung", false, c.message);
  const WorkerResult* r = std::get_if<WorkerResult>(&result);
  std::string problem = r ? "" : std::get<ResultProblem>(result).what;
  std::string msg = r ? r->message() : "";
  const int code = c.exit_code.value_or(-1);
  const std::optional<ExitCode> exit = c.exit_code ? exit_code_of(code) : std::nullopt;
  // Exit codes that say what went wrong even without a result file.
  const bool telling =
      exit == ExitCode::bad_input || exit == ExitCode::unstable || exit == ExitCode::internal;

  // A yielded worker also says so in result.json: that is how an attempt that yielded while
  // no orchestrator watched (its exit code lost) is still resumed from its checkpoint.
  if (exit == ExitCode::yielded || (!c.exit_code && r && r->status == ResultStatus::yielded)) {
    v.attempt_state = "yielded";
    v.reason = "yielded";
    v.message = "the worker checkpointed and stopped on request";
    if (!c.batch_state.empty()) v.message += " (Slurm " + c.batch_state + ")";
    return v;
  }
  // Slurm ended the job for its own reasons (scancel, time limit, memory, node): a failure
  // named by the state, retried. A job Slurm no longer knows and whose result file does not
  // settle it is "unknown", never done. FAILED (a non-zero exit) and COMPLETED fall through to
  // the worker contract: its exit codes say more (exit 3, unstable, is not worth a retry).
  if (!c.batch_state.empty() && c.batch_state != "COMPLETED" && c.batch_state != "FAILED") {
    if (c.batch_state == "unknown" && r && holds_packing(r->status)) return succeed(msg);
    return fail(c.batch_state, false, c.message);
  }
  if (c.batch_state == "FAILED" && r == nullptr && !telling)
    return fail("FAILED", false, c.message + "; result.json " + problem);
  if (r) {
    if (holds_packing(r->status)) {
      if (c.exit_code && exit != ExitCode::ok)
        return fail("internal_error", false,
                    fmt::format("exit code {} with a {} result", code, name(r->status)));
      return succeed(msg);
    }
    if (r->status == ResultStatus::unstable) {
      // The same job would blow up the same way; a retry needs a different job (smaller dt).
      v = fail("unstable", true, msg);
      v.ingest = true;
      return v;
    }
    // status error
    if (exit == ExitCode::bad_input) return fail("bad_input", true, msg);
    return fail("internal_error", false, msg.empty() ? fmt::format("exit code {}", code) : msg);
  }
  if (exit == ExitCode::ok)
    return fail("corrupt_result", false, "exit code 0 but result.json " + problem);
  if (exit == ExitCode::bad_input)
    return fail("bad_input", true, "exit code 2 (bad input); result.json " + problem);
  if (exit == ExitCode::unstable)
    return fail("unstable", true, "exit code 3 (unstable); result.json " + problem);
  if (exit == ExitCode::internal)
    return fail("internal_error", false, "exit code 4 (internal error); result.json " + problem);
  std::string how = c.signal      ? c.message
                    : c.exit_code ? fmt::format("exit code {}", code)
                                  : (c.message.empty() ? "ended" : c.message);
  return fail("crashed", false, how + "; result.json " + problem);
}

}  // namespace jamlab::orch
