#include "store/scaling_store.hpp"

#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

ScalingStore Store::scaling_store() {
  return ScalingStore(db_);
}

std::vector<BisectedHistory> ScalingStore::histories(std::int64_t bisection_stage_id) {
  std::vector<BisectedHistory> out;
  Statement q(db_,
              "SELECT h.id, h.label, h.spec, b.status, b.phi_c, b.lo, b.hi FROM histories h"
              " JOIN bisections b ON b.history_id=h.id WHERE h.stage_id=? ORDER BY h.id");
  q.bind(1, bisection_stage_id);
  while (q.step())
    out.push_back({q.int64(0), q.text(1), nlohmann::json::parse(q.text(2)), q.text(3),
                   q.opt_real(4), q.real(5), q.real(6)});
  return out;
}

std::vector<HistoryPacking> ScalingStore::packings_above(std::int64_t history_id, double phi) {
  std::vector<HistoryPacking> out;
  Statement q(db_,
              "SELECT DISTINCT r.job_id, r.phi, r.pressure, r.z, r.classification FROM job_uses u"
              " JOIN results r ON r.job_id=u.job_id JOIN jobs j ON j.id=u.job_id"
              " WHERE u.history_id=? AND r.phi > ? AND r.status IN ('converged', 'not_converged')"
              " AND json_extract(j.spec, '$.protocol.relax.stop_when_certain') IS NOT 1"
              " ORDER BY r.phi, r.job_id");
  q.bind(1, history_id).bind(2, phi);
  while (q.step())
    out.push_back({q.int64(0), q.opt_real(1), q.opt_real(2), q.opt_real(3), q.opt_text(4)});
  return out;
}

bool ScalingStore::has_fit(std::int64_t stage_id, std::int64_t history_id) {
  Statement q(db_, "SELECT 1 FROM fits WHERE stage_id=? AND history_id=?");
  q.bind(1, stage_id).bind(2, history_id);
  return q.step();
}

void ScalingStore::save_fit(std::int64_t stage_id, std::int64_t history_id, const std::string& mode,
                            const std::string& status, const ScalingFit& f, int n_points,
                            const nlohmann::json& points) {
  auto opt = [&](double v) { return status == "ok" ? std::optional<double>(v) : std::nullopt; };
  Statement(db_,
            "INSERT OR REPLACE INTO fits(stage_id, history_id, mode, status, message, phi_c,"
            " phi_c_se, z_c, z_c_se, alpha, alpha_se, a, a_se, beta, beta_se, b, b_se, n_points,"
            " points, created_at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind(1, stage_id)
      .bind(2, history_id)
      .bind(3, mode)
      .bind(4, status)
      .bind(5, f.message.empty() ? std::optional<std::string>() : f.message)
      .bind(6, opt(f.phi_c))
      .bind(7, opt(f.phi_c_se))
      .bind(8, opt(f.z_c))
      .bind(9, opt(f.z_c_se))
      .bind(10, opt(f.alpha))
      .bind(11, opt(f.alpha_se))
      .bind(12, opt(f.a))
      .bind(13, opt(f.a_se))
      .bind(14, opt(f.beta))
      .bind(15, opt(f.beta_se))
      .bind(16, opt(f.b))
      .bind(17, opt(f.b_se))
      .bind(18, n_points)
      .bind(19, points.dump())
      .bind(20, now_iso())
      .run();
}

}  // namespace jamlab::orch
