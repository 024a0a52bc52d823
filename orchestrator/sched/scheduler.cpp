#include "sched/scheduler.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>

#include "contract/atomic_file.hpp"
#include "contract/worker_result.hpp"
#include "exec/attempt_verdict.hpp"
#include "exec/local_executor.hpp"
#include "sched/build_info.hpp"
#include "store/attempt_store.hpp"
#include "store/study_progress.hpp"
#include "util/clock.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {

Scheduler::Scheduler(Db& db, const Study& study, Executor& executor, SchedulerOptions options)
    : store_(db), study_(study), executor_(executor), opt_(std::move(options)) {
  store_.set_worker_sha(opt_.worker_sha);
  if (opt_.host.empty()) opt_.host = host_name();
  if (opt_.pid == 0) opt_.pid = ::getpid();
  if (opt_.slots < 1) opt_.slots = 1;
  ctx_.study = &study_;
}

void Scheduler::register_study() {
  ctx_.study_id = store_.register_study(study_.record(), opt_.allow_new_version);
  for (const auto& s : study_.stages)
    ctx_.stage_ids[s.name] = store_.ensure_stage(ctx_.study_id, s.record());
  controllers_ = make_controllers(ctx_);
}

bool orchestrator_alive(const std::string& host, std::int64_t pid, double heartbeat_age_s,
                        const std::string& this_host, double stale_after_s) {
  if (host == this_host) return process_alive(pid, "jamlab");
  return heartbeat_age_s < stale_after_s;
}

bool Scheduler::session_alive(const SessionRow& s) {
  return orchestrator_alive(s.host, s.pid, now() - parse_iso(s.heartbeat_at), opt_.host,
                            opt_.stale_after_s);
}

void Scheduler::open_session() {
  Transaction tx = store_.transaction();
  for (const auto& s : store_.open_sessions()) {
    if (session_alive(s))
      throw DatabaseBusy(fmt::format(
          "another jamlab (pid {} on {}, last heartbeat {}) is running this database; stop it "
          "first, or wait {} s after it died on another host",
          s.pid, s.host, s.heartbeat_at, opt_.stale_after_s));
    store_.end_session(s.id, "died");
  }
  std::int64_t build = store_.register_build("orchestrator", kOrchVersion, kOrchCommit,
                                             kOrchCompiler, kOrchBuildType, kOrchFlags);
  store_.begin_session(build, opt_.host, opt_.pid, opt_.command, executor_.name(), opt_.slots);
  register_study();
  tx.commit();
}

void Scheduler::finish_attempt(std::int64_t attempt_id, std::int64_t job_id, const Completion& c,
                               const std::filesystem::path& work_dir) {
  auto result = contract::read_worker_result(work_dir / "result.json");
  Verdict v = judge_attempt(c, result);
  store_.end_attempt(attempt_id, v.attempt_state, v.reason, v.message, c.exit_code, c.signal);
  if (v.ingest) {
    const auto& r = std::get<contract::WorkerResult>(result);
    store_.ingest_result(job_id, attempt_id, r.json, r.text);
  }
  if (v.job_done) {
    store_.job_done(job_id);
  } else if (v.attempt_state == "yielded") {
    store_.job_requeue(job_id, false, "yielded");
  } else if (v.permanent || store_.job_failures(job_id) + 1 >= study_.execution.max_attempts) {
    store_.job_failed(job_id, v.reason, v.message);
  } else {
    store_.job_requeue(job_id, true, v.reason);
  }

  log_attempt_end(job_id, attempt_id, v);
}

namespace {

// A measured value for the log: "-" where the database holds NULL, never "nan".
std::string shown(const std::optional<double>& x, const char* format) {
  return x ? fmt::format(fmt::runtime(format), *x) : std::string("-");
}

}  // namespace

void Scheduler::log_attempt_end(std::int64_t job_id, std::int64_t attempt_id, const Verdict& v) {
  JobLine job = store_.attempt_store().job_line(job_id);
  std::string what;
  if (auto r = store_.result(job_id); r && v.job_done)
    what =
        fmt::format("{} {} phi={} P={} Z={}", r->status, r->classification.value_or("-"),
                    shown(r->phi, "{:.6f}"), shown(r->pressure, "{:.4g}"), shown(r->z, "{:.3f}"));
  else
    what = fmt::format("{} ({})", v.reason, v.message);
  auto target = get_dotted(job.spec, "protocol.phi");
  double took = started_.count(attempt_id) ? now() - started_[attempt_id] : NAN;
  started_.erase(attempt_id);
  auto level = v.job_done ? spdlog::level::info : spdlog::level::warn;
  if (opt_.progress) opt_.progress->clear();
  // The integer id is what `jamlab show` and the tables take; the history says which run.
  spdlog::log(level, "job {} ({}) attempt {}, history {}, phi target {}: {} -> {}{}", job_id,
              job.hash.substr(0, 12), job.attempts, job.history ? *job.history : "-",
              target ? target->dump() : "-", what, job.state,
              std::isfinite(took) ? fmt::format(" [{:.1f} s]", took) : "");
}

void Scheduler::recover() {
  Transaction tx = store_.transaction();
  if (executor_.executes())
    for (const auto& a : store_.running_attempts())
      if (!a.record.external_id.empty() && a.record.executor != executor_.name())
        throw ExecutorMismatch(fmt::format(
            "attempt {} of job {} is {} job {}: continue with --executor {} (or cancel that job "
            "there and run with --executor {} to have it re-queued)",
            a.record.number, a.record.job_hash.substr(0, 12), a.record.executor,
            a.record.external_id, a.record.executor, a.record.executor));
  for (const auto& a : store_.running_attempts()) {
    AttemptRecord rec = a.record;
    rec.timeout_s = study_.execution.timeout_s;
    rec.hang_s = study_.execution.hang_s;
    auto has_result = [&] {
      return std::holds_alternative<contract::WorkerResult>(
          contract::read_worker_result(rec.work_dir / "result.json"));
    };
    bool finished = has_result();
    bool adopted = false;
    if (!finished) {
      adopted = executor_.executes() && executor_.reattach(rec) == Reattach::adopted;
      // It may have written its result and exited between the first look and the reattach.
      finished = !adopted && has_result();
    }
    if (finished) {
      // It finished while nobody watched: its result is as good as any.
      store_.event("attempt.recovered", {{"how", "result file present"}},
                   {.job = a.job_id, .attempt = rec.attempt_id});
      Completion c;
      c.attempt_id = rec.attempt_id;
      c.message = "finished while no orchestrator ran";
      finish_attempt(rec.attempt_id, a.job_id, c, rec.work_dir);
    } else if (adopted) {
      store_.attempt_store().adopt(rec.attempt_id, store_.session());
      store_.event("attempt.reattached",
                   {{"pid", rec.pid.value_or(0)}, {"external_id", rec.external_id}},
                   {.job = a.job_id, .attempt = rec.attempt_id});
      started_[rec.attempt_id] = rec.started_at;
      if (auto found = executor_.found_launch(rec.attempt_id))
        store_.record_launch(rec.attempt_id, *found);
      spdlog::info("re-attached to running attempt {} of job {}", rec.number,
                   rec.job_hash.substr(0, 12));
    } else {
      store_.end_attempt(rec.attempt_id, "lost", "orchestrator_died",
                         "the orchestrator that ran it died and the process is gone", std::nullopt,
                         std::nullopt);
      store_.job_requeue(a.job_id, false, "attempt lost");
      spdlog::info("attempt {} of job {} was lost with its orchestrator; re-queued", rec.number,
                   rec.job_hash.substr(0, 12));
    }
  }
  store_.requeue_orphan_jobs();
  tx.commit();
}

void Scheduler::reconcile_all() {
  for (auto& c : controllers_) c->reconcile(store_);
}

bool Scheduler::fail_if_start_missing(const PendingJob& job) {
  auto kind = get_dotted(job.spec, "protocol.start.kind");
  if (!kind || !kind->is_string() || kind->get<std::string>() != "checkpoint") return false;
  auto path = get_dotted(job.spec, "protocol.start.path");
  std::error_code ec;
  if (!path || !path->is_string() ||
      !std::filesystem::path(path->get<std::string>()).is_absolute() ||
      std::filesystem::is_regular_file(path->get<std::string>(), ec))
    return false;
  spdlog::warn("job {}: start checkpoint {} is missing", job.hash.substr(0, 12),
               path->get<std::string>());
  store_.job_failed(job.id, "checkpoint_missing", path->get<std::string>());
  return true;
}

std::optional<std::filesystem::path> Scheduler::yield_checkpoint(const PendingJob& job) {
  auto prev = store_.yield_checkpoint(job.id);
  if (!prev) return std::nullopt;
  std::filesystem::path ckpt = std::filesystem::path(*prev) / "checkpoint-yield.bin";
  std::error_code ec;
  if (std::filesystem::is_regular_file(ckpt, ec)) return ckpt;
  spdlog::warn("job {}: yielded attempt left no {}; starting over", job.hash.substr(0, 12),
               ckpt.string());
  return std::nullopt;
}

Scheduler::NewAttempt Scheduler::record_attempt(PendingJob job) {
  NewAttempt a;
  // A job whose last attempt yielded (walltime, SIGUSR1) continues from that attempt's
  // checkpoint instead of starting over.
  a.resume = yield_checkpoint(job);
  a.dir = opt_.runs_dir / job.hash.substr(0, 16) / fmt::format("attempt-{}", job.attempts + 1);
  a.id = store_.start_attempt(job, executor_.name(), a.dir.string());
  if (a.resume) store_.set_resume_from(a.id, a.resume->string());
  a.job = std::move(job);
  return a;
}

LaunchInfo Scheduler::start_worker(const NewAttempt& a) {
  LaunchRequest r = launch_request(a.job, a.id, a.dir);
  r.resume_checkpoint = a.resume;
  try {
    std::filesystem::create_directories(a.dir);
    // The worker resumes through its job file: the same job, starting from the checkpoint
    // (which holds the step count and the compression's anchor, so the run continues where it
    // stopped).
    nlohmann::json spec = a.job.spec;
    if (a.resume)
      spec["protocol"]["start"] = {{"kind", "checkpoint"}, {"path", a.resume->string()}};
    contract::write_file_atomically(r.job_file, spec.dump(2) + "\n");
    return executor_.launch(r);
  } catch (const std::exception& e) {
    give_up_launch(a, e.what());
  }
}

void Scheduler::give_up_launch(const NewAttempt& a, const std::string& why) {
  // Disk full, a read-only or vanished runs directory: nothing the job did wrong. The
  // attempt is given up without counting and the run stops; the same command continues
  // once the directory is writable again. (If even this cannot be recorded, the next start
  // finds the attempt running without a process and re-queues it the same way.)
  try {
    Transaction tx = store_.transaction();
    store_.end_attempt(a.id, "lost", "launch_failed", why, std::nullopt, std::nullopt);
    store_.job_requeue(a.job.id, false, "launch failed");
    tx.commit();
  } catch (const std::exception&) {
  }
  throw StorageError(fmt::format(
      "cannot start an attempt in {}: {}. Nothing was lost: make room or make the directory "
      "writable, then run the same command again",
      a.dir.string(), why));
}

bool Scheduler::launch_next() {
  NewAttempt a;
  {
    Transaction tx = store_.transaction();
    std::optional<PendingJob> job = store_.next_pending(ctx_.study_id);
    if (!job) return false;
    // A job branching from a checkpoint that is gone (a trunk's directory cleaned up) would
    // fail with bad input: fail it here, and the bisection replaces it with a job from scratch.
    if (fail_if_start_missing(*job)) {
      reconcile_all();
      tx.commit();
      return true;
    }
    a = record_attempt(std::move(*job));
    tx.commit();
  }
  // The attempt is recorded before anything starts: a crash from here on leaves a 'running'
  // attempt that the next start finds and resolves.
  LaunchInfo info = start_worker(a);
  started_[a.id] = now();
  if (info.deferred) return true;  // recorded by flush_launches()
  Transaction tx = store_.transaction();
  store_.record_launch(a.id, info);
  tx.commit();
  return true;
}

void Scheduler::flush_launches() {
  auto launched = executor_.flush();
  if (launched.empty()) return;
  Transaction tx = store_.transaction();
  for (const auto& [attempt_id, info] : launched) store_.record_launch(attempt_id, info);
  tx.commit();
}

void Scheduler::handle(const Completion& c) {
  Transaction tx = store_.transaction();
  auto attempt = store_.attempt_store().find(c.attempt_id);
  if (!attempt || attempt->state != "running") return;  // already resolved
  finish_attempt(c.attempt_id, attempt->job_id, c, attempt->work_dir);
  reconcile_all();
  tx.commit();
}

RunSummary Scheduler::summary() {
  JobTally jobs = store_.study_progress().jobs(ctx_.study_id);
  RunSummary s;
  s.jobs_total = jobs.total;
  s.jobs_done = jobs.done;
  s.jobs_failed = jobs.failed;
  return s;
}

double Scheduler::eta_seconds() {
  auto avg = store_.study_progress().mean_attempt_s();
  if (!avg) return NAN;
  auto s = summary();
  int more = 0;
  for (auto& c : controllers_) more += c->expected_more_jobs(store_);
  int remaining = s.jobs_total - s.jobs_done - s.jobs_failed + more;
  return *avg * std::ceil(static_cast<double>(remaining) / opt_.slots);
}

void Scheduler::report_progress() {
  if (!opt_.progress || !opt_.progress->enabled()) return;
  auto s = summary();
  int more = 0;
  for (auto& c : controllers_) more += c->expected_more_jobs(store_);
  opt_.progress->update(s.jobs_done + s.jobs_failed, s.jobs_total + more, executor_.running(),
                        eta_seconds());
}

void Scheduler::log_progress() {
  auto s = summary();
  int more = 0;
  for (auto& c : controllers_) more += c->expected_more_jobs(store_);
  spdlog::info("progress: {}/{} jobs done, {} failed, {} running, ETA {}", s.jobs_done,
               s.jobs_total + more, s.jobs_failed, executor_.running(),
               format_duration(eta_seconds()));
}

LaunchRequest Scheduler::launch_request(const PendingJob& job, std::int64_t attempt_id,
                                        const std::filesystem::path& dir) const {
  LaunchRequest r;
  r.attempt_id = attempt_id;
  r.job_hash = job.hash;
  r.attempt_number = job.attempts + 1;
  r.work_dir = dir;
  r.job_file = dir / "job.json";
  r.threads = study_.execution.threads_per_worker;
  r.timeout_s = study_.execution.timeout_s;
  r.hang_s = study_.execution.hang_s;
  return r;
}

int Scheduler::plan() {
  // Everything below is rolled back: a dry run shows the first wave and leaves no trace.
  Transaction tx = store_.transaction();
  ctx_.study_id = store_.register_study(study_.record(), opt_.allow_new_version);
  for (const auto& s : study_.stages)
    ctx_.stage_ids[s.name] = store_.ensure_stage(ctx_.study_id, s.record());
  controllers_ = make_controllers(ctx_);
  reconcile_all();
  int n = 0;
  while (auto job = store_.next_pending(ctx_.study_id)) {
    auto dir =
        opt_.runs_dir / job->hash.substr(0, 16) / fmt::format("attempt-{}", job->attempts + 1);
    std::int64_t id = store_.start_attempt(*job, executor_.name(), dir.string());
    executor_.launch(launch_request(*job, id, dir));
    ++n;
  }
  return n;
}

void Scheduler::cancel_running(const char* why) {
  Transaction tx = store_.transaction();
  for (const auto& a : store_.running_attempts()) {
    executor_.cancel(a.record.attempt_id);
    store_.end_attempt(a.record.attempt_id, "cancelled", "cancelled", why, std::nullopt,
                       std::nullopt);
    store_.job_requeue(a.job_id, false, "cancelled");
  }
  store_.end_session(*store_.session(), "interrupted");
  tx.commit();
}

bool Scheduler::handle_interrupt(RunLoop& loop) {
  if (opt_.progress) opt_.progress->clear();
  // Attempts that ended meanwhile keep their results.
  for (const auto& c : executor_.wait(std::chrono::milliseconds(0))) handle(c);
  if (opt_.interrupt->load() > 1 ||
      (loop.yielding && now() - loop.yield_asked_at > opt_.yield_grace_s)) {
    spdlog::warn("stopping {} running worker(s) now; their attempts are cancelled",
                 executor_.running());
    cancel_running("interrupted by the user");
    return true;
  }
  if (!loop.yielding) {
    loop.yielding = true;
    loop.yield_asked_at = now();
    int asked = 0;
    for (const auto& a : store_.running_attempts()) {
      if (executor_.request_yield(a.record.attempt_id)) {
        ++asked;
        continue;
      }
      executor_.cancel(a.record.attempt_id);  // cannot checkpoint: stop it as before
      Transaction tx = store_.transaction();
      store_.end_attempt(a.record.attempt_id, "cancelled", "cancelled", "interrupted by the user",
                         std::nullopt, std::nullopt);
      store_.job_requeue(a.job_id, false, "cancelled");
      tx.commit();
    }
    spdlog::warn(
        "interrupted: {} running worker(s) asked to checkpoint and stop; the same command "
        "resumes them (interrupt again to stop them at once)",
        asked);
  }
  if (executor_.running() > 0) return false;
  Transaction tx = store_.transaction();
  store_.end_session(*store_.session(), "interrupted");
  tx.commit();
  spdlog::warn("interrupted: every worker has stopped; run the same command to continue");
  return true;
}

Scheduler::RunLoop Scheduler::start_loop() {
  RunLoop loop;
  loop.last_beat = now();
  loop.last_progress_line = now();
  loop.progress_lines = opt_.progress_every_s > 0 && !(opt_.progress && opt_.progress->enabled());
  return loop;
}

bool Scheduler::fill_slots() {
  bool launched = false;
  while (executor_.running() < opt_.slots && launch_next()) launched = true;
  return launched;
}

bool Scheduler::finish_if_no_work() {
  Transaction tx = store_.transaction();
  reconcile_all();
  if (store_.next_pending(ctx_.study_id).has_value()) {
    tx.commit();
    return false;
  }
  store_.end_session(*store_.session(), "finished");
  tx.commit();
  return true;
}

bool Scheduler::handle_completions(RunLoop& loop) {
  const auto done = executor_.wait(opt_.poll);
  // A job already waiting (another stage's, another history's) starts before the results
  // are ingested, so that the ingestion overlaps its run instead of holding the freed slot.
  // Which jobs run does not change: only jobs known before these results can start here, and
  // a probe's start checkpoint only shortens its compression.
  if (!done.empty() && !loop.yielding) fill_slots();
  for (const auto& c : done) {
    loop.dirty = true;
    handle(c);
    ++loop.handled;
    if (opt_.stop_dead_after && opt_.stop_dead_after(loop.handled)) return true;
  }
  return false;
}

void Scheduler::log_progress_if_due(RunLoop& loop) {
  if (!loop.progress_lines || now() - loop.last_progress_line < opt_.progress_every_s) return;
  log_progress();
  loop.last_progress_line = now();
}

void Scheduler::heartbeat_if_due(RunLoop& loop) {
  if (now() - loop.last_beat <= opt_.heartbeat_s) return;
  std::vector<std::int64_t> ids;
  for (const auto& a : store_.running_attempts()) ids.push_back(a.record.attempt_id);
  Transaction tx = store_.transaction();
  store_.heartbeat(ids);
  tx.commit();
  loop.last_beat = now();
}

RunSummary Scheduler::run() {
  open_session();
  recover();
  {
    Transaction tx = store_.transaction();
    reconcile_all();
    tx.commit();
  }
  RunLoop loop = start_loop();
  while (true) {
    if (opt_.interrupt && opt_.interrupt->load() > 0 && handle_interrupt(loop)) {
      RunSummary result = summary();
      result.interrupted = true;
      return result;
    }
    if (!loop.yielding && fill_slots()) loop.dirty = true;
    flush_launches();
    if (loop.dirty) report_progress();
    loop.dirty = false;
    if (executor_.running() == 0 && !loop.yielding) {
      if (finish_if_no_work()) break;
      continue;
    }
    if (handle_completions(loop)) {
      RunSummary s = summary();
      s.handled = loop.handled;
      return s;  // as if killed: no session end, attempts left running
    }
    log_progress_if_due(loop);
    heartbeat_if_due(loop);
  }
  if (opt_.progress) opt_.progress->clear();
  if (loop.progress_lines) log_progress();  // a log always ends with where the study stands
  RunSummary result = summary();
  result.handled = loop.handled;
  result.finished = true;
  return result;
}

}  // namespace jamlab::orch
