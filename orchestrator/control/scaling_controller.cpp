#include "control/scaling_controller.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "logic/bisection.hpp"
#include "logic/power_law_fit.hpp"
#include "study/job_builder.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

struct HistoryRow {
  std::int64_t id;
  std::string label;
  nlohmann::json spec;
  std::string status;
  std::optional<double> phi_c;
  double lo = 0, hi = 0;  // the final bracket: highest unjammed and lowest jammed probe
};

std::vector<HistoryRow> histories(Store& store, std::int64_t bisection_stage) {
  std::vector<HistoryRow> out;
  Statement q(store.db(),
              "SELECT h.id, h.label, h.spec, b.status, b.phi_c, b.lo, b.hi FROM histories h"
              " JOIN bisections b ON b.history_id=h.id WHERE h.stage_id=? ORDER BY h.id");
  q.bind(1, bisection_stage);
  while (q.step())
    out.push_back({q.int64(0), q.text(1), nlohmann::json::parse(q.text(2)), q.text(3),
                   q.opt_real(4), q.real(5), q.real(6)});
  return out;
}

}  // namespace

void ScalingController::reconcile(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  std::int64_t bis_stage = ctx_.stage_ids.at(stage_.scaling.bisection);
  std::string status = store.stage_status(stage_id);
  if (status == "done") return;
  if (status == "pending") store.set_stage_status(stage_id, "active");
  bool all_done = store.stage_status(bis_stage) == "done";
  for (const auto& h : histories(store, bis_stage)) {
    if (h.status == "running") {
      all_done = false;
      continue;
    }
    if (!h.phi_c) continue;  // no_bracket or failed: nothing to scale from
    Statement count(store.db(),
                    "SELECT COUNT(*), SUM(j.state IN ('pending', 'running')) FROM job_uses u"
                    " JOIN jobs j ON j.id=u.job_id WHERE u.stage_id=? AND u.history_id=?");
    count.bind(1, stage_id).bind(2, h.id);
    count.step();
    if (count.int64(0) == 0) {
      for (double d : stage_.scaling.dphi)
        store.ensure_job(job_at_phi(h.spec, round_phi(*h.phi_c + d)), kPriorityScaling, stage_id,
                         h.id, "scaling");
      // Jobs shared with earlier work may be finished already; look again.
      count.reset();
      count.bind(1, stage_id).bind(2, h.id);
      count.step();
    }
    if (count.int64(1) > 0) {
      all_done = false;
      continue;
    }
    Statement has_fit(store.db(), "SELECT 1 FROM fits WHERE stage_id=? AND history_id=?");
    has_fit.bind(1, stage_id).bind(2, h.id);
    if (!has_fit.step()) fit(store, stage_id, h.id, h.label, *h.phi_c, h.lo);
  }
  if (all_done) store.set_stage_status(stage_id, "done");
}

void ScalingController::fit(Store& store, std::int64_t stage_id, std::int64_t history_id,
                            const std::string& label, double phi_c, double bracket_lo) {
  const Stage* bis = ctx_.study->stage(stage_.scaling.bisection);
  std::vector<ScalingPoint> pts;
  nlohmann::json used = nlohmann::json::array();
  // Every jammed packing of the history above the bisection's phi_c: the scaling points and
  // the bisection's own jammed probes, which are packings of the same compression. At
  // N ~ 1e3 the six scaling points alone leave Z_c to single-packing noise (emulsion-small:
  // Z_c 5.51 and 5.74 from them, 6.00 and 5.91 with the probes added).
  // Probes stopped once their answer was certain (stop_when_certain) were not relaxed in
  // full: their pressure is an answer's by-product, not a measurement, so they stay out.
  Statement q(store.db(),
              "SELECT DISTINCT r.job_id, r.phi, r.pressure, r.z, r.classification FROM job_uses u"
              " JOIN results r ON r.job_id=u.job_id JOIN jobs j ON j.id=u.job_id"
              " WHERE u.history_id=? AND r.phi > ? AND r.status IN ('converged', 'not_converged')"
              " AND json_extract(j.spec, '$.protocol.relax.stop_when_certain') IS NOT 1"
              " ORDER BY r.phi, r.job_id");
  q.bind(1, history_id).bind(2, phi_c);
  while (q.step()) {
    auto cls = q.opt_text(4);
    auto p = q.opt_real(2);
    if (!bis->bisection.jammed.is_jammed(cls, p)) {
      // Unjammed above phi_c: it contradicts the bracket. Left out of the fit, but recorded,
      // so that status, report and v_table count it (near phi_c jamming is probabilistic).
      store.event("history.contradiction",
                  {{"history", history_id},
                   {"label", label},
                   {"phi", q.opt_real(1).value_or(NAN)},
                   {"phi_c", phi_c},
                   {"classification", cls.value_or("")},
                   {"pressure", p.value_or(NAN)}},
                  {.study = ctx_.study_id, .job = q.int64(0)});
      continue;
    }
    if (q.is_null(1) || q.is_null(3)) continue;
    pts.push_back({q.real(1), q.real(2), q.real(3)});
    used.push_back({q.real(1), q.real(2), q.real(3), q.int64(0)});
  }
  for (const char* mode : {"free", "fixed"}) {
    bool fixed = std::string(mode) == "fixed";
    ScalingFit f;
    std::string status;
    if (static_cast<int>(pts.size()) < stage_.scaling.min_points) {
      status = "too_few_points";
      f.message = fmt::format("{} jammed packings, min_points is {}", pts.size(),
                              stage_.scaling.min_points);
    } else {
      // phi_c cannot lie below a probe that relaxed unjammed: a free optimum there is a
      // finite-size wobble of the fit.
      f = fixed ? fit_scaling(pts, phi_c, phi_c) : fit_scaling_above(pts, bracket_lo, phi_c);
      status = f.ok ? "ok" : "failed";
    }
    auto opt = [&](double v) { return status == "ok" ? std::optional<double>(v) : std::nullopt; };
    Statement(store.db(),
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
        .bind(18, static_cast<int>(pts.size()))
        .bind(19, used.dump())
        .bind(20, now_iso())
        .run();
    store.event("fit." + status, {{"history", label}, {"mode", mode}, {"points", pts.size()}},
                {.study = ctx_.study_id});
    if (status == "ok")
      spdlog::info(
          "fit {} (phi_c {}): phi_c={:.5f}±{:.1g} Z_c={:.3f}±{:.2g} alpha={:.3f}±{:.2g} "
          "beta={:.3f}±{:.2g} ({} points)",
          label, mode, f.phi_c, f.phi_c_se, f.z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se,
          pts.size());
    else
      spdlog::warn("fit {} (phi_c {}): {}: {}", label, mode, status, f.message);
  }
}

int ScalingController::expected_more_jobs(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  std::int64_t bis_stage = ctx_.stage_ids.at(stage_.scaling.bisection);
  int more = 0;
  for (const auto& h : histories(store, bis_stage)) {
    if (h.status != "running") continue;
    more += static_cast<int>(stage_.scaling.dphi.size());
  }
  if (store.stage_status(bis_stage) == "pending")
    more += static_cast<int>(ctx_.study->stage(stage_.scaling.bisection)->combinations.size() *
                             stage_.scaling.dphi.size());
  (void)stage_id;
  return more;
}

}  // namespace jamlab::orch
