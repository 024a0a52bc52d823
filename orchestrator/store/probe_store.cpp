#include "store/probe_store.hpp"

#include "store/store.hpp"

namespace jamlab::orch {

ProbeStore Store::probe_store() {
  return ProbeStore(db_);
}

std::vector<ProbeRow> ProbeStore::probes(std::int64_t bisection_id) {
  std::vector<ProbeRow> out;
  Statement q(db_,
              "SELECT p.phi, p.job_id, p.jammed, j.state, p.round, j.spec FROM bisection_probes p"
              " JOIN jobs j ON j.id=p.job_id WHERE p.bisection_id=? ORDER BY p.round, p.phi");
  q.bind(1, bisection_id);
  while (q.step())
    out.push_back({q.real(0), q.int64(1), q.opt_int64(2), q.text(3), static_cast<int>(q.int64(4)),
                   q.text(5)});
  return out;
}

void ProbeStore::add(std::int64_t bisection_id, int round, double phi, std::int64_t job_id) {
  Statement(db_,
            "INSERT OR IGNORE INTO bisection_probes(bisection_id, round, phi, job_id)"
            " VALUES (?, ?, ?, ?)")
      .bind(1, bisection_id)
      .bind(2, round)
      .bind(3, phi)
      .bind(4, job_id)
      .run();
}

void ProbeStore::set_job(std::int64_t bisection_id, int round, double phi, std::int64_t job_id) {
  Statement(db_, "UPDATE bisection_probes SET job_id=? WHERE bisection_id=? AND round=? AND phi=?")
      .bind(1, job_id)
      .bind(2, bisection_id)
      .bind(3, round)
      .bind(4, phi)
      .run();
}

void ProbeStore::set_jammed(std::int64_t bisection_id, int round, double phi, bool jammed) {
  Statement(db_, "UPDATE bisection_probes SET jammed=? WHERE bisection_id=? AND round=? AND phi=?")
      .bind(1, jammed ? 1 : 0)
      .bind(2, bisection_id)
      .bind(3, round)
      .bind(4, phi)
      .run();
}

void ProbeStore::mark_anomaly(std::int64_t bisection_id, int round, double phi) {
  Statement(db_, "UPDATE bisection_probes SET anomaly=1 WHERE bisection_id=? AND round=? AND phi=?")
      .bind(1, bisection_id)
      .bind(2, round)
      .bind(3, phi)
      .run();
}

}  // namespace jamlab::orch
