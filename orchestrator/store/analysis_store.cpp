#include "store/analysis_store.hpp"

#include <cmath>

#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {

AnalysisStore Store::analysis_store() {
  return AnalysisStore(db_);
}
namespace {

std::optional<double> ok_value(bool ok, double v) {
  return ok && std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

}  // namespace

std::vector<std::int64_t> AnalysisStore::bisection_stages(std::int64_t study_id) {
  std::vector<std::int64_t> out;
  Statement q(db_, "SELECT id FROM stages WHERE study_id=? AND kind='bisection' ORDER BY idx");
  q.bind(1, study_id);
  while (q.step()) out.push_back(q.int64(0));
  return out;
}

std::optional<std::int64_t> AnalysisStore::scaling_stage_of(
    std::int64_t study_id, const std::string& bisection_stage_name) {
  Statement q(db_,
              "SELECT id FROM stages WHERE study_id=? AND kind='scaling'"
              " AND json_extract(spec, '$.bisection')=?");
  q.bind(1, study_id).bind(2, bisection_stage_name);
  if (!q.step()) return std::nullopt;
  return q.int64(0);
}

std::string AnalysisStore::stage_name(std::int64_t stage_id) {
  Statement q(db_, "SELECT name FROM stages WHERE id=?");
  q.bind(1, stage_id);
  return q.step() ? q.text(0) : "";
}

std::vector<HistoryEstimate> AnalysisStore::histories(std::int64_t bisection_stage_id) {
  std::vector<HistoryEstimate> out;
  Statement q(db_,
              "SELECT h.id, h.label, h.spec, b.status, b.phi_c, b.lo, b.hi, b.anomalies"
              " + (SELECT COUNT(*) FROM events e WHERE e.kind='history.contradiction'"
              "    AND json_extract(e.detail, '$.history')=h.id)"
              " FROM histories h JOIN bisections b ON b.history_id=h.id WHERE h.stage_id=?"
              " ORDER BY h.id");
  q.bind(1, bisection_stage_id);
  while (q.step())
    out.push_back({q.int64(0), q.text(1), nlohmann::json::parse(q.text(2)), q.text(3),
                   q.opt_real(4), q.real(5), q.real(6), static_cast<int>(q.int64(7))});
  return out;
}

std::vector<PackingOutcome> AnalysisStore::probe_outcomes(std::int64_t history_id) {
  std::vector<PackingOutcome> out;
  // One answer per phi: a probe re-run in a later round is the same packing.
  Statement q(db_,
              "SELECT p.phi, MAX(p.jammed) FROM bisection_probes p JOIN bisections b"
              " ON b.id=p.bisection_id WHERE b.history_id=? AND p.jammed IS NOT NULL"
              " GROUP BY p.phi ORDER BY p.phi");
  q.bind(1, history_id);
  while (q.step()) out.push_back({q.real(0), q.int64(1) != 0});
  return out;
}

std::vector<AnalysisStore::ScalingResult> AnalysisStore::scaling_results(std::int64_t history_id) {
  std::vector<ScalingResult> out;
  Statement q(db_,
              "SELECT DISTINCT r.job_id, r.phi, r.classification, r.pressure FROM job_uses u"
              " JOIN results r ON r.job_id=u.job_id WHERE u.history_id=? AND u.role='scaling'"
              " AND r.status IN ('converged', 'not_converged') AND r.phi IS NOT NULL"
              " ORDER BY r.phi");
  q.bind(1, history_id);
  while (q.step()) out.push_back({q.real(1), q.opt_text(2), q.opt_real(3)});
  return out;
}

std::vector<FitRow> AnalysisStore::fits(std::int64_t history_id) {
  std::vector<FitRow> out;
  Statement q(db_,
              "SELECT mode, status, COALESCE(message, ''), phi_c, phi_c_se, z_c, z_c_se, alpha,"
              " alpha_se, a, a_se, beta, beta_se, b, b_se, n_points, points, quality IS NOT NULL"
              " FROM fits WHERE history_id=? ORDER BY mode");
  q.bind(1, history_id);
  while (q.step()) {
    FitRow r;
    r.mode = q.text(0);
    r.status = q.text(1);
    r.message = q.text(2);
    auto v = [&](int c) { return q.opt_real(c).value_or(NAN); };
    ScalingFit& f = r.fit;
    f.ok = r.status == "ok";
    f.message = r.message;
    f.phi_c = v(3), f.phi_c_se = v(4), f.z_c = v(5), f.z_c_se = v(6), f.alpha = v(7);
    f.alpha_se = v(8), f.a = v(9), f.a_se = v(10), f.beta = v(11), f.beta_se = v(12);
    f.b = v(13), f.b_se = v(14), f.n = static_cast<int>(q.int64(15));
    for (const auto& p : nlohmann::json::parse(q.text(16)))
      r.points.push_back({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
    r.assessed = q.int64(17) != 0;
    out.push_back(std::move(r));
  }
  return out;
}

Unsettled AnalysisStore::unsettled(std::int64_t history_id) {
  Unsettled u;
  Statement pts(db_,
                "SELECT COUNT(*), COALESCE(SUM(r.status = 'not_converged'), 0)"
                " FROM fits f, json_each(f.points) p"
                " LEFT JOIN results r ON r.job_id = json_extract(p.value, '$[3]')"
                " WHERE f.history_id=? AND f.mode='fixed'");
  pts.bind(1, history_id);
  if (pts.step()) u.of = static_cast<int>(pts.int64(0)), u.points = static_cast<int>(pts.int64(1));
  Statement ends(db_,
                 "SELECT DISTINCT p.phi FROM bisection_probes p JOIN bisections b"
                 " ON b.id=p.bisection_id JOIN results r ON r.job_id=p.job_id"
                 " WHERE b.history_id=? AND r.status='not_converged'"
                 " AND (abs(p.phi - b.lo) < 1e-12 OR abs(p.phi - b.hi) < 1e-12) ORDER BY p.phi");
  ends.bind(1, history_id);
  while (ends.step()) u.bracket.push_back(ends.real(0));
  return u;
}

void AnalysisStore::set_fit_assessment(std::int64_t history_id, const std::string& mode,
                                       const FitAssessment& a) {
  const BootstrapFit& b = a.boot;
  bool ok = b.replicates > 0;
  Statement(db_,
            "UPDATE fits SET quality=?, quality_causes=?, boot_replicates=?, phi_c_lo=?,"
            " phi_c_hi=?, z_c_lo=?, z_c_hi=?, alpha_lo=?, alpha_hi=?, beta_lo=?, beta_hi=?"
            " WHERE history_id=? AND mode=?")
      .bind(1, a.quality)
      .bind(2, a.causes.empty() ? std::optional<std::string>() : a.causes)
      .bind(3, b.replicates)
      .bind(4, ok_value(ok && mode == "free", b.phi_c.lo))
      .bind(5, ok_value(ok && mode == "free", b.phi_c.hi))
      .bind(6, ok_value(ok, b.z_c.lo))
      .bind(7, ok_value(ok, b.z_c.hi))
      .bind(8, ok_value(ok, b.alpha.lo))
      .bind(9, ok_value(ok, b.alpha.hi))
      .bind(10, ok_value(ok, b.beta.lo))
      .bind(11, ok_value(ok, b.beta.hi))
      .bind(12, history_id)
      .bind(13, mode)
      .run();
}

std::optional<std::string> AnalysisStore::ensemble_fingerprint(std::int64_t stage_id,
                                                               const std::string& key) {
  Statement q(db_, "SELECT fingerprint FROM ensembles WHERE stage_id=? AND key=?");
  q.bind(1, stage_id).bind(2, key);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

namespace {

// The columns of ensembles that upsert_ensemble writes, each bound by its name.
const std::vector<std::string> kEnsembleColumns = {"stage_id",
                                                   "key",
                                                   "label",
                                                   "fingerprint",
                                                   "n_seeds",
                                                   "seeds",
                                                   "phi_c_mean",
                                                   "phi_c_sd",
                                                   "phi_c_se",
                                                   "phi_c_ci68",
                                                   "phi_half",
                                                   "phi_half_se",
                                                   "phi_half_ci68",
                                                   "window_width",
                                                   "window_unresolved",
                                                   "window_message",
                                                   "n_probes",
                                                   "fit_status",
                                                   "fit_message",
                                                   "z_c",
                                                   "z_c_se",
                                                   "alpha",
                                                   "alpha_se",
                                                   "beta",
                                                   "beta_se",
                                                   "n_points",
                                                   "boot_replicates",
                                                   "z_c_lo",
                                                   "z_c_hi",
                                                   "alpha_lo",
                                                   "alpha_hi",
                                                   "beta_lo",
                                                   "beta_hi",
                                                   "contradictions",
                                                   "fit_quality",
                                                   "fit_causes",
                                                   "fit_lo",
                                                   "fit_hi",
                                                   "free_fit_status",
                                                   "free_fit_message",
                                                   "phi_c_free",
                                                   "phi_c_free_se",
                                                   "z_c_free",
                                                   "z_c_free_se",
                                                   "alpha_free",
                                                   "alpha_free_se",
                                                   "beta_free",
                                                   "beta_free_se",
                                                   "free_boot_replicates",
                                                   "phi_c_free_lo",
                                                   "phi_c_free_hi",
                                                   "z_c_free_lo",
                                                   "z_c_free_hi",
                                                   "alpha_free_lo",
                                                   "alpha_free_hi",
                                                   "beta_free_lo",
                                                   "beta_free_hi",
                                                   "updated_at"};

std::optional<std::string> text_or_null(const std::string& t) {
  return t.empty() ? std::optional<std::string>() : std::optional<std::string>(t);
}

// The seeds' phi_c and the jamming window.
void bind_phi_c(Statement& q, const EnsembleRow& e) {
  q.bind(":stage_id", e.stage_id)
      .bind(":key", e.key)
      .bind(":label", e.label)
      .bind(":fingerprint", e.fingerprint)
      .bind(":n_seeds", e.n_seeds)
      .bind(":seeds", e.seeds.dump())
      .bind(":phi_c_mean", e.phi_c_mean)
      .bind(":phi_c_sd", e.phi_c_sd)
      .bind(":phi_c_se", e.phi_c_se)
      .bind(":phi_c_ci68", e.phi_c_ci68)
      .bind(":phi_half", e.phi_half)
      .bind(":phi_half_se", e.phi_half_se)
      .bind(":phi_half_ci68", e.phi_half_ci68)
      .bind(":window_width", e.window_width)
      .bind(":window_unresolved", e.window_unresolved ? 1 : 0)
      .bind(":window_message", text_or_null(e.window_message))
      .bind(":n_probes", e.n_probes)
      .bind(":contradictions", e.contradictions);
}

// One form of the pooled fit: `suffix` "" for phi_c fixed (migration 008's columns), "_free"
// for phi_c free.
void bind_fit(Statement& q, const std::optional<ScalingFit>& fit, const BootstrapFit& boot,
              const std::string& suffix) {
  const bool ok = fit && fit->ok, boot_ok = ok && boot.replicates > 0;
  auto fv = [&](double ScalingFit::*m) { return ok_value(ok, fit ? (*fit).*m : NAN); };
  auto bv = [&](const Interval& i, bool hi) { return ok_value(boot_ok, hi ? i.hi : i.lo); };
  auto name = [&](const char* base, const char* tail = "") {
    return std::string(":") + base + suffix + tail;
  };
  q.bind(name("z_c"), fv(&ScalingFit::z_c))
      .bind(name("z_c", "_se"), fv(&ScalingFit::z_c_se))
      .bind(name("alpha"), fv(&ScalingFit::alpha))
      .bind(name("alpha", "_se"), fv(&ScalingFit::alpha_se))
      .bind(name("beta"), fv(&ScalingFit::beta))
      .bind(name("beta", "_se"), fv(&ScalingFit::beta_se))
      .bind(name("z_c", "_lo"), bv(boot.z_c, false))
      .bind(name("z_c", "_hi"), bv(boot.z_c, true))
      .bind(name("alpha", "_lo"), bv(boot.alpha, false))
      .bind(name("alpha", "_hi"), bv(boot.alpha, true))
      .bind(name("beta", "_lo"), bv(boot.beta, false))
      .bind(name("beta", "_hi"), bv(boot.beta, true));
  if (suffix.empty()) return;
  q.bind(":phi_c_free", fv(&ScalingFit::phi_c))
      .bind(":phi_c_free_se", fv(&ScalingFit::phi_c_se))
      .bind(":phi_c_free_lo", bv(boot.phi_c, false))
      .bind(":phi_c_free_hi", bv(boot.phi_c, true));
}

void bind_fits(Statement& q, const EnsembleRow& e) {
  bind_fit(q, e.fit, e.boot, "");
  bind_fit(q, e.free_fit, e.free_boot, "_free");
  q.bind(":fit_status", text_or_null(e.fit_status))
      .bind(":fit_message", text_or_null(e.fit_message))
      .bind(":n_points", e.fit ? e.fit->n : 0)
      .bind(":boot_replicates", e.boot.replicates)
      .bind(":free_fit_status", text_or_null(e.free_fit_status))
      .bind(":free_fit_message", text_or_null(e.free_fit_message))
      .bind(":free_boot_replicates", e.free_boot.replicates)
      .bind(":fit_quality", text_or_null(e.fit_quality))
      .bind(":fit_causes", text_or_null(e.fit_causes))
      .bind(":fit_lo", e.fit_bracket ? std::optional<double>(e.fit_bracket->first) : std::nullopt)
      .bind(":fit_hi", e.fit_bracket ? std::optional<double>(e.fit_bracket->second) : std::nullopt);
}

}  // namespace

void AnalysisStore::upsert_ensemble(const EnsembleRow& e) {
  std::string names, params, updates;
  for (const auto& c : kEnsembleColumns) {
    names += (names.empty() ? "" : ", ") + c;
    params += (params.empty() ? ":" : ", :") + c;
    if (c != "stage_id" && c != "key")
      updates += (updates.empty() ? "" : ", ") + c + "=excluded." + c;
  }
  Statement q(db_, "INSERT INTO ensembles(" + names + ") VALUES (" + params +
                       ") ON CONFLICT(stage_id, key) DO UPDATE SET " + updates);
  bind_phi_c(q, e);
  bind_fits(q, e);
  q.bind(":updated_at", now_iso()).run();
  replace_members(e);
}

void AnalysisStore::replace_members(const EnsembleRow& e) {
  Statement id(db_, "SELECT id FROM ensembles WHERE stage_id=? AND key=?");
  id.bind(1, e.stage_id).bind(2, e.key);
  id.step();
  std::int64_t eid = id.int64(0);
  Statement(db_, "DELETE FROM ensemble_members WHERE ensemble_id=?").bind(1, eid).run();
  for (auto h : e.members)
    Statement(db_, "INSERT INTO ensemble_members(ensemble_id, history_id) VALUES (?, ?)")
        .bind(1, eid)
        .bind(2, h)
        .run();
}

}  // namespace jamlab::orch
