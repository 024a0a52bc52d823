#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "exec/local_executor.hpp"
#include "sched/progress.hpp"
#include "sched/scheduler.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

namespace {

void print_stages(Db& d, std::int64_t sid) {
  std::cout << fmt::format("  {:<20} {:<10} {:<9} {:>7} {:>7} {:>7} {:>7}\n", "stage", "kind",
                           "status", "pending", "running", "done", "failed");
  Statement st(d,
               "SELECT st.name, st.kind, st.status, SUM(j.state='pending'), SUM(j.state='running'),"
               " SUM(j.state='done'), SUM(j.state='failed') FROM stages st LEFT JOIN job_uses u"
               " ON u.stage_id=st.id LEFT JOIN jobs j ON j.id=u.job_id WHERE st.study_id=?"
               " GROUP BY st.id ORDER BY st.idx");
  st.bind(1, sid);
  while (st.step())
    std::cout << fmt::format("  {:<20} {:<10} {:<9} {:>7} {:>7} {:>7} {:>7}\n", st.text(0),
                             st.text(1), st.text(2), st.opt_int64(3).value_or(0),
                             st.opt_int64(4).value_or(0), st.opt_int64(5).value_or(0),
                             st.opt_int64(6).value_or(0));
}

// Each bisection's bracket, with its cost and what is wrong with it.
void print_bisections(Db& d, std::int64_t sid) {
  Statement b(d,
              "SELECT v.label, v.status, v.lo, v.hi, v.probes, v.max_probes, v.phi_c, v.anomalies,"
              " v.message,"
              // The cost of the bisection: over every job its stage asked for on this
              // history (probes, the trunk, replaced branches; not the scaling packings),
              // the simulated steps (and compression steps), the worker wall times summed,
              // and the span from the first attempt's start to the last one's end.
              " (SELECT SUM(r.steps) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
              "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id),"
              " (SELECT SUM(r.compression_steps) FROM job_uses u JOIN results r"
              "  ON r.job_id=u.job_id WHERE u.history_id=v.history_id"
              "  AND u.stage_id=hs.stage_id),"
              " (SELECT SUM(r.wall_time) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
              "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id),"
              // Attempts since this version was created: a job reused from an earlier version
              // ran then, and its time is that version's.
              " (SELECT (julianday(MAX(a.ended_at)) - julianday(MIN(a.started_at))) * 86400.0"
              "  FROM job_uses u JOIN attempts a ON a.job_id=u.job_id"
              "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id"
              "  AND a.started_at >= s.created_at),"
              " (SELECT COUNT(*) FROM job_uses u JOIN jobs j ON j.id=u.job_id"
              "  WHERE u.history_id=v.history_id AND u.stage_id=hs.stage_id"
              "  AND json_extract(j.spec, '$.protocol.start.kind')='checkpoint'),"
              " (SELECT COUNT(*) FROM job_uses u JOIN results r ON r.job_id=u.job_id"
              "  JOIN attempts a ON a.id=r.attempt_id WHERE u.history_id=v.history_id"
              "  AND u.stage_id=hs.stage_id AND a.started_at < s.created_at),"
              // Results of one history that came from different worker binaries.
              " (SELECT COUNT(DISTINCT a.worker_sha) FROM job_uses u JOIN results r"
              "  ON r.job_id=u.job_id JOIN attempts a ON a.id=r.attempt_id"
              "  WHERE u.history_id=v.history_id),"
              " (SELECT COUNT(*) FROM events e WHERE e.kind='history.contradiction'"
              "  AND json_extract(e.detail, '$.history')=v.history_id)"
              " FROM v_phi_c v JOIN studies s ON s.name=v.study AND s.version=v.version"
              " JOIN histories hs ON hs.id=v.history_id"
              " WHERE s.id=? ORDER BY v.history_id");
  b.bind(1, sid);
  bool header = false;
  while (b.step()) {
    if (!header) std::cout << "  bisections:\n", header = true;
    auto phi_c = b.opt_real(6);
    std::cout << fmt::format(
        "    {:<40} {:<10} [{:.6f}, {:.6f}] width {:.2g}  {}/{} probes{}{}{}\n", b.text(0),
        b.text(1), b.real(2), b.real(3), b.real(3) - b.real(2), b.int64(4), b.int64(5),
        phi_c ? fmt::format("  phi_c {:.6f}", *phi_c) : "",
        b.int64(7) ? fmt::format("  ANOMALIES {}", b.int64(7)) : "",
        b.is_null(8) ? "" : "  (" + b.text(8) + ")");
    std::cout << fmt::format(
        "      cost: {} steps ({} compressing), worker wall {:.1f} s, elapsed {:.1f} s, {} "
        "branched probes{}\n",
        b.opt_int64(9).value_or(0), b.opt_int64(10).value_or(0), b.opt_real(11).value_or(0.0),
        b.opt_real(12).value_or(0.0), b.opt_int64(13).value_or(0),
        b.int64(14) ? fmt::format(", {} job(s) reused from an earlier version", b.int64(14)) : "");
    if (b.int64(16) > 0)
      std::cout << fmt::format(
          "      CONTRADICTIONS: {} packing(s) above phi_c relaxed unjammed (left out of the "
          "fit; events history.contradiction)\n",
          b.int64(16));
    if (b.int64(15) > 1)
      std::cout << fmt::format(
          "      MIXED BUILDS: its results come from {} different worker binaries "
          "(attempts.worker_sha)\n",
          b.int64(15));
  }
}

// The running orchestrator, if any; returns its slots (1 when none runs).
int print_session(Db& d) {
  Statement sess(d,
                 "SELECT pid, host, heartbeat_at, slots FROM sessions WHERE ended_at IS NULL"
                 " ORDER BY id DESC LIMIT 1");
  int slots = 1;
  if (sess.step()) {
    slots = static_cast<int>(sess.int64(3));
    const std::int64_t pid = sess.int64(0);
    const std::string host = sess.text(1);
    const double age = now_seconds() - parse_iso(sess.text(2));
    // The scheduler's own test of a live session (Scheduler::session_alive): on this host the
    // pid must still be a jamlab; elsewhere the heartbeat (every 5 s) must be recent.
    const bool here = host == host_name();
    const bool alive = here ? process_alive(pid, "jamlab") : age < kStaleSessionS;
    std::string state = "";
    if (!alive)
      state = here ? fmt::format(": DEAD, pid {} is gone and its session was never closed", pid)
                   : fmt::format(": STALE, no heartbeat for over {:.0f} s", kStaleSessionS);
    std::cout << fmt::format("orchestrator: pid {} on {}, heartbeat {} ago ({} slots){}\n", pid,
                             host, format_duration(age), slots, state);
    if (!alive)
      std::cout << "  jobs shown as running are not running; the next `jamlab run` on this "
                   "database resolves them and continues\n";
  } else {
    std::cout << "orchestrator: none running\n";
  }
  return slots;
}

void print_eta(Db& d, int slots) {
  Statement eta(d,
                "SELECT AVG((julianday(ended_at)-julianday(started_at))*86400.0),"
                " (SELECT COUNT(*) FROM jobs WHERE state IN ('pending','running')) FROM attempts"
                " WHERE state='succeeded'");
  eta.step();
  if (auto avg = eta.opt_real(0))
    std::cout << fmt::format(
        "ETA for the {} queued jobs: {} (mean job {}; bisections add more)\n", eta.int64(1),
        format_duration(*avg * std::ceil(eta.int64(1) / double(slots))), format_duration(*avg));
}

}  // namespace

int status_command(const std::filesystem::path& file) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  Db& d = *db;
  Statement studies(d, "SELECT id, name, version, created_at FROM studies ORDER BY id");
  while (studies.step()) {
    std::int64_t sid = studies.int64(0);
    std::cout << fmt::format("study {} (version {}, created {})\n", studies.text(1),
                             studies.int64(2), studies.text(3));
    print_stages(d, sid);
    print_bisections(d, sid);
  }
  Statement fails(d, "SELECT failure_reason, COUNT(*) FROM jobs WHERE state='failed' GROUP BY 1");
  while (fails.step()) std::cout << fmt::format("failed: {} x {}\n", fails.int64(1), fails.text(0));
  print_eta(d, print_session(d));
  return kExitOk;
}

}  // namespace jamlab::orch
