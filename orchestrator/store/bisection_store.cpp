#include "store/bisection_store.hpp"

#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

BisectionStore Store::bisection_store() {
  return BisectionStore(db_);
}

namespace {

std::optional<std::string> unless_empty(const std::string& s) {
  return s.empty() ? std::optional<std::string>() : s;
}

}  // namespace

std::vector<BisectionRow> BisectionStore::of_stage(std::int64_t stage_id, bool running_only) {
  std::vector<BisectionRow> rows;
  Statement q(db_,
              "SELECT b.id, b.history_id, b.lo, b.hi, b.probes, b.round, b.status, b.phi_c,"
              " b.anomalies, b.message, h.spec, h.label FROM bisections b"
              " JOIN histories h ON h.id=b.history_id WHERE h.stage_id=?"
              " AND (? = 0 OR b.status='running') ORDER BY b.id");
  q.bind(1, stage_id).bind(2, running_only ? 1 : 0);
  while (q.step()) {
    BisectionRow r;
    r.id = q.int64(0);
    r.history_id = q.int64(1);
    r.state.lo = q.real(2);
    r.state.hi = q.real(3);
    r.state.probes = static_cast<int>(q.int64(4));
    r.state.round = static_cast<int>(q.int64(5));
    r.state.status = q.text(6);
    r.state.phi_c = q.opt_real(7);
    r.state.anomalies = static_cast<int>(q.int64(8));
    r.state.message = q.opt_text(9).value_or("");
    r.history_spec = nlohmann::json::parse(q.text(10));
    r.label = q.text(11);
    rows.push_back(std::move(r));
  }
  return rows;
}

bool BisectionStore::exists(std::int64_t history_id) {
  Statement q(db_, "SELECT 1 FROM bisections WHERE history_id=?");
  q.bind(1, history_id);
  return q.step();
}

std::int64_t BisectionStore::create(std::int64_t history_id, const BisectionState& state,
                                    const BisectionParams& p) {
  Statement(db_,
            "INSERT INTO bisections(history_id, lo, hi, tolerance, max_probes, probes, round,"
            " status, phi_c, message, updated_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, history_id)
      .bind(2, state.lo)
      .bind(3, state.hi)
      .bind(4, p.tolerance)
      .bind(5, p.max_probes)
      .bind(6, state.probes)
      .bind(7, state.round)
      .bind(8, state.status)
      .bind(9, state.phi_c)
      .bind(10, unless_empty(state.message))
      .bind(11, now_iso())
      .run();
  return db_.last_insert_id();
}

void BisectionStore::save(std::int64_t id, const BisectionState& state) {
  Statement(db_,
            "UPDATE bisections SET lo=?, hi=?, probes=?, round=?, status=?, phi_c=?, anomalies=?,"
            " message=?, updated_at=? WHERE id=?")
      .bind(1, state.lo)
      .bind(2, state.hi)
      .bind(3, state.probes)
      .bind(4, state.round)
      .bind(5, state.status)
      .bind(6, state.phi_c)
      .bind(7, state.anomalies)
      .bind(8, unless_empty(state.message))
      .bind(9, now_iso())
      .bind(10, id)
      .run();
}

std::optional<JobOutput> BisectionStore::job_output(const std::string& hash) {
  Statement q(db_,
              "SELECT j.id, j.state, r.raw, a.work_dir FROM jobs j LEFT JOIN results r"
              " ON r.job_id=j.id LEFT JOIN attempts a ON a.id=r.attempt_id WHERE j.hash=?");
  q.bind(1, hash);
  if (!q.step()) return std::nullopt;
  return JobOutput{q.int64(0), q.text(1), q.opt_text(2), q.opt_text(3)};
}

}  // namespace jamlab::orch
