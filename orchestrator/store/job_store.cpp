#include <fmt/format.h>

#include "store/store.hpp"
#include "util/canonical_json.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

JobRef Store::ensure_job(const nlohmann::json& spec, int priority, std::int64_t stage_id,
                         std::optional<std::int64_t> history_id, const std::string& role) {
  JobRef ref;
  std::string canon = canonical_dump(spec);
  ref.hash = canonical_hash(spec);
  std::string now = now_iso();
  Statement(db_,
            "INSERT OR IGNORE INTO jobs(hash, spec, priority, created_at, updated_at)"
            " VALUES (?, ?, ?, ?, ?)")
      .bind(1, ref.hash)
      .bind(2, canon)
      .bind(3, priority)
      .bind(4, now)
      .bind(5, now)
      .run();
  ref.created = db_.changes() > 0;
  Statement q(db_, "SELECT id, state FROM jobs WHERE hash=?");
  q.bind(1, ref.hash);
  q.step();
  ref.id = q.int64(0);
  ref.state = q.text(1);
  if (!ref.created)
    Statement(db_, "UPDATE jobs SET priority=MAX(priority, ?) WHERE id=?")
        .bind(1, priority)
        .bind(2, ref.id)
        .run();
  Statement(
      db_, "INSERT OR IGNORE INTO job_uses(job_id, stage_id, history_id, role) VALUES (?, ?, ?, ?)")
      .bind(1, ref.id)
      .bind(2, stage_id)
      .bind(3, history_id)
      .bind(4, role)
      .run();
  if (ref.created)
    event("job.created", {{"hash", ref.hash}, {"stage", stage_id}, {"role", role}},
          {.job = ref.id});
  return ref;
}

std::string Store::job_state(std::int64_t job_id) {
  Statement q(db_, "SELECT state FROM jobs WHERE id=?");
  q.bind(1, job_id);
  q.step();
  return q.text(0);
}

std::string Store::job_state_by_hash(const std::string& hash) {
  Statement q(db_, "SELECT state FROM jobs WHERE hash=?");
  q.bind(1, hash);
  return q.step() ? q.text(0) : std::string();
}

std::optional<PendingJob> Store::next_pending(std::int64_t study_id) {
  Statement q(db_,
              "SELECT j.id, j.hash, j.spec, j.attempts FROM jobs j WHERE j.state='pending' AND "
              "EXISTS (SELECT 1 FROM job_uses u JOIN stages s ON s.id=u.stage_id "
              "WHERE u.job_id=j.id AND s.study_id=?) ORDER BY j.priority DESC, j.id LIMIT 1");
  q.bind(1, study_id);
  if (!q.step()) return std::nullopt;
  return PendingJob{q.int64(0), q.text(1), nlohmann::json::parse(q.text(2)),
                    static_cast<int>(q.int64(3))};
}

std::int64_t Store::start_attempt(const PendingJob& job, const std::string& executor,
                                  const std::string& work_dir) {
  std::string now = now_iso();
  int number = job.attempts + 1;
  Statement(db_,
            "INSERT INTO attempts(job_id, number, session_id, executor, work_dir, state,"
            " started_at, heartbeat_at, worker_sha) VALUES (?, ?, ?, ?, ?, 'running', ?, ?,"
            " NULLIF(?, ''))")
      .bind(1, job.id)
      .bind(2, number)
      .bind(3, session_)
      .bind(4, executor)
      .bind(5, work_dir)
      .bind(6, now)
      .bind(7, now)
      .bind(8, worker_sha_)
      .run();
  std::int64_t id = db_.last_insert_id();
  Statement(db_, "UPDATE jobs SET state='running', attempts=?, updated_at=? WHERE id=?")
      .bind(1, number)
      .bind(2, now)
      .bind(3, job.id)
      .run();
  event("attempt.started", {{"number", number}, {"work_dir", work_dir}},
        {.job = job.id, .attempt = id});
  return id;
}

void Store::record_launch(std::int64_t attempt_id, const LaunchInfo& info) {
  Statement(db_, "UPDATE attempts SET host=?, pid=?, external_id=?, array_index=? WHERE id=?")
      .bind(1, info.host)
      .bind(2, info.pid)
      .bind(3, info.external_id.empty() ? std::optional<std::string>() : info.external_id)
      .bind(4, info.array_index ? std::optional<std::int64_t>(*info.array_index) : std::nullopt)
      .bind(5, attempt_id)
      .run();
  nlohmann::json d = {{"host", info.host}};
  if (info.pid) d["pid"] = *info.pid;
  if (!info.external_id.empty()) d["external_id"] = info.external_id;
  if (info.array_index) d["array_index"] = *info.array_index;
  event("attempt.launched", d, {.job = attempt_job(attempt_id), .attempt = attempt_id});
}

void Store::set_resume_from(std::int64_t attempt_id, const std::string& checkpoint) {
  Statement(db_, "UPDATE attempts SET resume_from=? WHERE id=?")
      .bind(1, checkpoint)
      .bind(2, attempt_id)
      .run();
}

std::optional<std::string> Store::yield_checkpoint(std::int64_t job_id) {
  // Only the latest attempt counts: a yielded attempt followed by a failed one (its resume
  // broke) starts over from scratch.
  Statement q(db_,
              "SELECT state, work_dir FROM attempts WHERE job_id=? ORDER BY number DESC LIMIT 1");
  q.bind(1, job_id);
  if (!q.step() || q.text(0) != "yielded") return std::nullopt;
  return q.text(1);
}

std::vector<RunningAttempt> Store::running_attempts() {
  std::vector<RunningAttempt> out;
  Statement q(db_,
              "SELECT a.id, j.hash, a.number, a.executor, a.host, a.pid, a.external_id, "
              "a.work_dir, a.started_at, a.job_id, a.session_id FROM attempts a "
              "JOIN jobs j ON j.id=a.job_id WHERE a.state='running' ORDER BY a.id");
  while (q.step()) {
    RunningAttempt r;
    r.record.attempt_id = q.int64(0);
    r.record.job_hash = q.text(1);
    r.record.number = static_cast<int>(q.int64(2));
    r.record.executor = q.text(3);
    r.record.host = q.text(4);
    r.record.pid = q.opt_int64(5);
    r.record.external_id = q.opt_text(6).value_or("");
    r.record.work_dir = q.text(7);
    r.record.started_at = parse_iso(q.text(8));
    r.job_id = q.int64(9);
    r.session_id = q.opt_int64(10);
    out.push_back(r);
  }
  return out;
}

void Store::end_attempt(std::int64_t attempt_id, const std::string& state,
                        const std::string& reason, const std::string& message,
                        std::optional<int> exit_code, std::optional<int> signal) {
  Statement(db_,
            "UPDATE attempts SET state=?, reason=?, message=?, exit_code=?, term_signal=?,"
            " ended_at=? WHERE id=?")
      .bind(1, state)
      .bind(2, reason)
      .bind(3, message)
      .bind(4, exit_code)
      .bind(5, signal)
      .bind(6, now_iso())
      .bind(7, attempt_id)
      .run();
  nlohmann::json d = {{"state", state}, {"reason", reason}};
  if (!message.empty()) d["message"] = message;
  if (exit_code) d["exit_code"] = *exit_code;
  if (signal) d["signal"] = *signal;
  event("attempt." + state, d, {.job = attempt_job(attempt_id), .attempt = attempt_id});
}

std::int64_t Store::attempt_job(std::int64_t attempt_id) {
  Statement q(db_, "SELECT job_id FROM attempts WHERE id=?");
  q.bind(1, attempt_id);
  q.step();
  return q.int64(0);
}

void Store::job_done(std::int64_t job_id) {
  Statement(db_, "UPDATE jobs SET state='done', updated_at=? WHERE id=?")
      .bind(1, now_iso())
      .bind(2, job_id)
      .run();
  event("job.done", {}, {.job = job_id});
}

void Store::job_requeue(std::int64_t job_id, bool count_failure, const std::string& why) {
  Statement(db_, "UPDATE jobs SET state='pending', failures=failures+?, updated_at=? WHERE id=?")
      .bind(1, count_failure ? 1 : 0)
      .bind(2, now_iso())
      .bind(3, job_id)
      .run();
  event("job.requeued", {{"why", why}, {"counted", count_failure}}, {.job = job_id});
}

void Store::job_failed(std::int64_t job_id, const std::string& reason, const std::string& message) {
  Statement(db_,
            "UPDATE jobs SET state='failed', failures=failures+1, failure_reason=?, updated_at=?"
            " WHERE id=?")
      .bind(1, message.empty() ? reason : reason + ": " + message)
      .bind(2, now_iso())
      .bind(3, job_id)
      .run();
  event("job.failed", {{"reason", reason}, {"message", message}}, {.job = job_id});
}

int Store::job_failures(std::int64_t job_id) {
  Statement q(db_, "SELECT failures FROM jobs WHERE id=?");
  q.bind(1, job_id);
  q.step();
  return static_cast<int>(q.int64(0));
}

void Store::requeue_orphan_jobs() {
  Statement q(db_,
              "SELECT id FROM jobs WHERE state='running' AND NOT EXISTS (SELECT 1 FROM attempts a"
              " WHERE a.job_id=jobs.id AND a.state='running')");
  std::vector<std::int64_t> ids;
  while (q.step()) ids.push_back(q.int64(0));
  for (auto id : ids) job_requeue(id, false, "running without a running attempt");
}

}  // namespace jamlab::orch
