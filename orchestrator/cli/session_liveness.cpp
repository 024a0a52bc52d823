#include "cli/session_liveness.hpp"

#include "exec/local_executor.hpp"
#include "sched/scheduler.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

double heartbeat_age_s(const OpenSession& s) {
  return now_seconds() - parse_iso(s.heartbeat_at);
}

bool session_alive(const OpenSession& s) {
  return orchestrator_alive(s.host, s.pid, heartbeat_age_s(s), host_name(), kStaleSessionS);
}

}  // namespace jamlab::orch
