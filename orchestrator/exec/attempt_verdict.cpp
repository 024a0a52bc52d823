#include "exec/attempt_verdict.hpp"

#include <fmt/format.h>

namespace jamlab::orch {

Verdict judge_attempt(const Completion& c, const std::variant<ResultFile, ResultProblem>& result) {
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
  const ResultFile* r = std::get_if<ResultFile>(&result);
  std::string problem = r ? "" : std::get<ResultProblem>(result).what;
  std::string msg = r && r->json.contains("message") && r->json["message"].is_string()
                        ? r->json["message"].get<std::string>()
                        : "";
  int code = c.exit_code.value_or(-1);

  // A yielded worker also says so in result.json: that is how an attempt that yielded while
  // no orchestrator watched (its exit code lost) is still resumed from its checkpoint.
  if (c.exit_code == 5 || (!c.exit_code && r && r->status == "yielded")) {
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
    if (c.batch_state == "unknown" && r &&
        (r->status == "converged" || r->status == "not_converged"))
      return succeed(msg);
    return fail(c.batch_state, false, c.message);
  }
  if (c.batch_state == "FAILED" && r == nullptr && code != 2 && code != 3 && code != 4)
    return fail("FAILED", false, c.message + "; result.json " + problem);
  if (r) {
    if (r->status == "converged" || r->status == "not_converged") {
      if (c.exit_code && code != 0)
        return fail("internal_error", false,
                    fmt::format("exit code {} with a {} result", code, r->status));
      return succeed(msg);
    }
    if (r->status == "unstable") {
      // The same job would blow up the same way; a retry needs a different job (smaller dt).
      v = fail("unstable", true, msg);
      v.ingest = true;
      return v;
    }
    // status error
    if (code == 2) return fail("bad_input", true, msg);
    return fail("internal_error", false, msg.empty() ? fmt::format("exit code {}", code) : msg);
  }
  switch (code) {
    case 0:
      return fail("corrupt_result", false, "exit code 0 but result.json " + problem);
    case 2:
      return fail("bad_input", true, "exit code 2 (bad input); result.json " + problem);
    case 3:
      return fail("unstable", true, "exit code 3 (unstable); result.json " + problem);
    case 4:
      return fail("internal_error", false, "exit code 4 (internal error); result.json " + problem);
    default:
      break;
  }
  std::string how = c.signal      ? c.message
                    : c.exit_code ? fmt::format("exit code {}", code)
                                  : (c.message.empty() ? "ended" : c.message);
  return fail("crashed", false, how + "; result.json " + problem);
}

}  // namespace jamlab::orch
