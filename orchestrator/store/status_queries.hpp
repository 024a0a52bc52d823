#pragma once
// What `jamlab status` shows of a database: its studies with their stages and bisections, the
// failures, the open orchestrator session and what the queue still holds.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

struct StudySummary {
  std::int64_t id = 0;
  std::string name;
  std::int64_t version = 0;
  std::string created_at;
};

struct StageJobCounts {
  std::string name, kind, status;
  std::int64_t pending = 0, running = 0, done = 0, failed = 0;
};

// One bisection's bracket and what it cost, over every job its stage asked for on this
// history (probes, the trunk, replaced branches; not the scaling packings).
struct BisectionSummary {
  std::string label, status;
  double lo = 0, hi = 0;
  std::int64_t probes = 0, max_probes = 0;
  std::optional<double> phi_c;
  std::int64_t anomalies = 0;
  std::optional<std::string> message;
  std::int64_t steps = 0, compression_steps = 0;
  double worker_wall_s = 0;  // the worker wall times summed
  // From the first attempt's start to the last one's end, over the attempts since this
  // version was created: a job reused from an earlier version ran then, and its time is that
  // version's.
  double elapsed_s = 0;
  std::int64_t branched_probes = 0;  // jobs that start from a checkpoint
  std::int64_t reused_jobs = 0;      // results whose attempt predates this version
  std::int64_t worker_builds = 0;    // distinct worker binaries behind the history's results
  std::int64_t contradictions = 0;   // history.contradiction events
};

struct FailureCount {
  std::string reason;
  std::int64_t jobs = 0;
};

// The latest session not closed; whether it is alive is for the caller to judge.
struct OpenSession {
  std::int64_t pid = 0;
  std::string host, heartbeat_at;
  int slots = 1;
};

struct QueueEstimate {
  std::optional<double> mean_attempt_s;  // over succeeded attempts; none before the first
  std::int64_t queued = 0;               // jobs pending or running
};

std::vector<StudySummary> list_studies(Db& db);
std::vector<StageJobCounts> stage_job_counts(Db& db, std::int64_t study_id);
std::vector<BisectionSummary> bisection_summaries(Db& db, std::int64_t study_id);
std::vector<FailureCount> failure_counts(Db& db);
std::optional<OpenSession> latest_open_session(Db& db);
QueueEstimate queue_estimate(Db& db);

}  // namespace jamlab::orch
