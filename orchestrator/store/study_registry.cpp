#include <fmt/format.h>

#include "store/store.hpp"
#include "util/canonical_json.hpp"
#include "util/clock.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {

std::int64_t Store::register_build(const std::string& component, const std::string& version,
                                   const std::string& commit, const std::string& compiler,
                                   const std::string& build_type, const std::string& flags) {
  Statement(db_,
            "INSERT OR IGNORE INTO builds(component, version, git_commit, compiler, build_type,"
            " flags, first_seen) VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind(1, component)
      .bind(2, version)
      .bind(3, commit)
      .bind(4, compiler)
      .bind(5, build_type)
      .bind(6, flags)
      .bind(7, now_iso())
      .run();
  Statement q(db_,
              "SELECT id FROM builds WHERE component=? AND version=? AND git_commit=? AND "
              "compiler=? AND build_type=? AND flags=?");
  q.bind(1, component)
      .bind(2, version)
      .bind(3, commit)
      .bind(4, compiler)
      .bind(5, build_type)
      .bind(6, flags);
  q.step();
  return q.int64(0);
}

std::int64_t Store::begin_session(std::optional<std::int64_t> build_id, const std::string& host,
                                  std::int64_t pid, const std::string& command,
                                  const std::string& executor, int slots) {
  std::string now = now_iso();
  Statement(db_,
            "INSERT INTO sessions(build_id, host, pid, command, executor, slots, started_at,"
            " heartbeat_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, build_id)
      .bind(2, host)
      .bind(3, pid)
      .bind(4, command)
      .bind(5, executor)
      .bind(6, slots)
      .bind(7, now)
      .bind(8, now)
      .run();
  session_ = db_.last_insert_id();
  event("session.started",
        {{"host", host}, {"pid", pid}, {"executor", executor}, {"slots", slots}});
  return *session_;
}

void Store::heartbeat(const std::vector<std::int64_t>& running_attempts) {
  std::string now = now_iso();
  if (session_)
    Statement(db_, "UPDATE sessions SET heartbeat_at=? WHERE id=?")
        .bind(1, now)
        .bind(2, *session_)
        .run();
  Statement up(db_, "UPDATE attempts SET heartbeat_at=? WHERE id=?");
  for (auto id : running_attempts) {
    up.bind(1, now).bind(2, id).run();
    up.reset();
  }
}

void Store::end_session(std::int64_t id, const std::string& reason) {
  Statement(db_, "UPDATE sessions SET ended_at=?, end_reason=? WHERE id=? AND ended_at IS NULL")
      .bind(1, now_iso())
      .bind(2, reason)
      .bind(3, id)
      .run();
  event("session.ended", {{"session", id}, {"reason", reason}});
}

std::vector<SessionRow> Store::open_sessions() {
  std::vector<SessionRow> out;
  Statement q(db_, "SELECT id, host, pid, heartbeat_at FROM sessions WHERE ended_at IS NULL");
  while (q.step()) out.push_back({q.int64(0), q.text(1), q.int64(2), q.text(3)});
  return out;
}

std::int64_t Store::register_study(const StudyRecord& study, bool allow_new_version) {
  Statement same(db_, "SELECT id FROM studies WHERE name=? AND content_hash=?");
  same.bind(1, study.name).bind(2, study.content_hash);
  if (same.step()) return same.int64(0);
  Statement latest(
      db_, "SELECT id, version, spec FROM studies WHERE name=? ORDER BY version DESC LIMIT 1");
  latest.bind(1, study.name);
  int version = 1;
  if (latest.step()) {
    version = static_cast<int>(latest.int64(1)) + 1;
    if (!allow_new_version) {
      auto old = nlohmann::json::parse(latest.text(2));
      auto now = study.spec;
      old.erase("description");
      now.erase("description");
      std::string where = first_difference(canonicalize(old), canonicalize(now));
      throw StudyConflict(fmt::format(
          "study '{}' in {} was created from different content (version {}); first difference "
          "at {}. Nothing was run. Re-run with --new-version to record this as version {} "
          "(finished jobs with identical specs are reused), or use another --db.",
          study.name, db_.file().string(), latest.int64(1), where, version));
    }
  }
  Statement(db_,
            "INSERT INTO studies(name, version, content_hash, spec, seed, created_at)"
            " VALUES (?, ?, ?, ?, ?, ?)")
      .bind(1, study.name)
      .bind(2, version)
      .bind(3, study.content_hash)
      .bind(4, study.spec.dump())
      .bind(5, study.seed)
      .bind(6, now_iso())
      .run();
  std::int64_t id = db_.last_insert_id();
  event("study.registered",
        {{"name", study.name}, {"version", version}, {"hash", study.content_hash}}, {.study = id});
  return id;
}

std::int64_t Store::ensure_stage(std::int64_t study_id, const StageRecord& stage) {
  Statement(db_,
            "INSERT OR IGNORE INTO stages(study_id, idx, name, kind, spec) VALUES (?, ?, ?, ?, ?)")
      .bind(1, study_id)
      .bind(2, stage.index)
      .bind(3, stage.name)
      .bind(4, stage.kind)
      .bind(5, stage.spec.dump())
      .run();
  Statement q(db_, "SELECT id FROM stages WHERE study_id=? AND name=?");
  q.bind(1, study_id).bind(2, stage.name);
  q.step();
  return q.int64(0);
}

std::string Store::stage_status(std::int64_t stage_id) {
  Statement q(db_, "SELECT status FROM stages WHERE id=?");
  q.bind(1, stage_id);
  q.step();
  return q.text(0);
}

void Store::set_stage_status(std::int64_t stage_id, const std::string& status) {
  if (stage_status(stage_id) == status) return;
  Statement(db_, "UPDATE stages SET status=? WHERE id=?").bind(1, status).bind(2, stage_id).run();
  event("stage." + status, {{"stage", stage_id}});
}

std::int64_t Store::ensure_history(std::int64_t stage_id, const HistorySpec& h) {
  const nlohmann::json& params = h.overrides;
  Statement(
      db_,
      "INSERT OR IGNORE INTO histories(stage_id, hash, params, spec, label) VALUES (?, ?, ?, ?, ?)")
      .bind(1, stage_id)
      .bind(2, h.hash)
      .bind(3, params.dump())
      .bind(4, h.spec.dump())
      .bind(5, h.label)
      .run();
  Statement q(db_, "SELECT id FROM histories WHERE stage_id=? AND hash=?");
  q.bind(1, stage_id).bind(2, h.hash);
  q.step();
  return q.int64(0);
}

}  // namespace jamlab::orch
