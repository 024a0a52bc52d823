#pragma once
// Whether the orchestrator a session row names is still running, by the scheduler's own test
// (orchestrator_alive, sched/scheduler.hpp) with this host's name and kStaleSessionS.
#include "store/status_queries.hpp"

namespace jamlab::orch {

bool session_alive(const OpenSession& s);
// Seconds since the session's last heartbeat.
double heartbeat_age_s(const OpenSession& s);

}  // namespace jamlab::orch
