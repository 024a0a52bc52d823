#include "exec/attempt_verdict.hpp"

#include <fmt/format.h>

#include "contract/exit_code.hpp"

namespace jamlab::orch {

using contract::exit_code_of;
using contract::ExitCode;
using contract::ResultStatus;

namespace {

Verdict failed(std::string reason, bool permanent, std::string message) {
  Verdict v;
  v.attempt_state = "failed";
  v.reason = std::move(reason);
  v.permanent = permanent;
  v.counts = true;
  v.message = std::move(message);
  return v;
}

Verdict succeeded(const std::string& message) {
  Verdict v;
  v.attempt_state = "succeeded";
  v.reason = "ok";
  v.ingest = true;
  v.job_done = true;
  v.message = message;
  return v;
}

// A yielded attempt is neither a success nor a failure: the job resumes from its checkpoint.
Verdict yielded(const Completion& c) {
  Verdict v;
  v.attempt_state = "yielded";
  v.reason = "yielded";
  v.message = "the worker checkpointed and stopped on request";
  if (!c.batch_state.empty()) v.message += " (Slurm " + c.batch_state + ")";
  return v;
}

// How the worker ended, as far as the exit code tells it.
struct ExitStatus {
  int code;                      // -1 when there is none
  std::optional<ExitCode> exit;  // a code of the worker contract, if it is one
};

// The worker left a readable result file: its status decides, checked against the exit code.
Verdict judge_result(const Completion& c, const WorkerResult& r, const ExitStatus& e) {
  const std::string msg = r.message();
  if (holds_packing(r.status)) {
    if (c.exit_code && e.exit != ExitCode::ok)
      return failed("internal_error", false,
                    fmt::format("exit code {} with a {} result", e.code, name(r.status)));
    return succeeded(msg);
  }
  if (r.status == ResultStatus::unstable) {
    // The same job would blow up the same way; a retry needs a different job (smaller dt).
    Verdict v = failed("unstable", true, msg);
    v.ingest = true;
    return v;
  }
  // status error
  if (e.exit == ExitCode::bad_input) return failed("bad_input", true, msg);
  return failed("internal_error", false, msg.empty() ? fmt::format("exit code {}", e.code) : msg);
}

// No readable result file: only the exit code (or the signal, or the executor) can say why.
Verdict judge_without_result(const Completion& c, const ExitStatus& e, const std::string& problem) {
  if (e.exit == ExitCode::ok)
    return failed("corrupt_result", false, "exit code 0 but result.json " + problem);
  if (e.exit == ExitCode::bad_input)
    return failed("bad_input", true, "exit code 2 (bad input); result.json " + problem);
  if (e.exit == ExitCode::unstable)
    return failed("unstable", true, "exit code 3 (unstable); result.json " + problem);
  if (e.exit == ExitCode::internal)
    return failed("internal_error", false, "exit code 4 (internal error); result.json " + problem);
  std::string how = c.signal      ? c.message
                    : c.exit_code ? fmt::format("exit code {}", e.code)
                                  : (c.message.empty() ? "ended" : c.message);
  return failed("crashed", false, how + "; result.json " + problem);
}

}  // namespace

Verdict judge_attempt(const Completion& c,
                      const std::variant<WorkerResult, ResultProblem>& result) {
  if (c.timed_out) return failed("timed_out", false, c.message);
  if (c.hung) return failed("hung", false, c.message);
  const WorkerResult* r = std::get_if<WorkerResult>(&result);
  std::string problem = r ? "" : std::get<ResultProblem>(result).what;
  const int code = c.exit_code.value_or(-1);
  const ExitStatus e{code, c.exit_code ? exit_code_of(code) : std::nullopt};
  // Exit codes that say what went wrong even without a result file.
  const bool telling =
      e.exit == ExitCode::bad_input || e.exit == ExitCode::unstable || e.exit == ExitCode::internal;

  // A yielded worker also says so in result.json: that is how an attempt that yielded while
  // no orchestrator watched (its exit code lost) is still resumed from its checkpoint.
  if (e.exit == ExitCode::yielded || (!c.exit_code && r && r->status == ResultStatus::yielded))
    return yielded(c);
  // Slurm ended the job for its own reasons (scancel, time limit, memory, node): a failure
  // named by the state, retried. A job Slurm no longer knows and whose result file does not
  // settle it is "unknown", never done. FAILED (a non-zero exit) and COMPLETED fall through to
  // the worker contract: its exit codes say more (exit 3, unstable, is not worth a retry).
  if (!c.batch_state.empty() && c.batch_state != "COMPLETED" && c.batch_state != "FAILED") {
    if (c.batch_state == "unknown" && r && holds_packing(r->status)) return succeeded(r->message());
    return failed(c.batch_state, false, c.message);
  }
  if (c.batch_state == "FAILED" && r == nullptr && !telling)
    return failed("FAILED", false, c.message + "; result.json " + problem);
  if (r) return judge_result(c, *r, e);
  return judge_without_result(c, e, problem);
}

}  // namespace jamlab::orch
