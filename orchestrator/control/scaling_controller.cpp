#include "control/scaling_controller.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "control/trunk_branch.hpp"
#include "logic/bisection.hpp"
#include "logic/power_law_fit.hpp"
#include "store/scaling_store.hpp"
#include "store/stage_jobs.hpp"
#include "study/job_builder.hpp"

namespace jamlab::orch {
void ScalingController::reconcile(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  std::int64_t bis_stage = ctx_.stage_ids.at(stage_.scaling.bisection);
  std::string status = store.stage_status(stage_id);
  if (status == "done") return;
  if (status == "pending") store.set_stage_status(stage_id, "active");
  bool all_done = store.stage_status(bis_stage) == "done";
  for (const auto& h : store.scaling_store().histories(bis_stage)) {
    if (h.status == "running") {
      all_done = false;
      continue;
    }
    if (!h.phi_c) continue;  // no_bracket or failed: nothing to scale from
    JobCount count = store.stage_jobs().of_history(stage_id, h.id);
    if (count.total == 0) {
      const std::optional<nlohmann::json> trunk = trunk_of(h);
      for (double d : stage_.scaling.dphi)
        add_packing(store, stage_id, h, round_phi(*h.phi_c + d), trunk);
      // Jobs shared with earlier work may be finished already; look again.
      count = store.stage_jobs().of_history(stage_id, h.id);
    }
    if (replace_failed_branches(store, stage_id, h))
      count = store.stage_jobs().of_history(stage_id, h.id);
    if (count.open > 0) {
      all_done = false;
      continue;
    }
    if (!store.scaling_store().has_fit(stage_id, h.id))
      fit(store, stage_id, h.id, h.label, *h.phi_c, h.lo);
  }
  if (all_done) store.set_stage_status(stage_id, "done");
}

std::optional<nlohmann::json> ScalingController::trunk_of(const BisectedHistory& h) const {
  const Stage* bis = ctx_.study->stage(stage_.scaling.bisection);
  if (!bis || !bis->bisection.branching) return std::nullopt;
  return trunk_spec(probe_history(*bis, h.spec), bis->bisection);
}

void ScalingController::add_packing(Store& store, std::int64_t stage_id, const BisectedHistory& h,
                                    double phi, const std::optional<nlohmann::json>& trunk) {
  const TrunkBranch b = trunk ? branch_from_trunk(store, *trunk, phi) : TrunkBranch{};
  if (b.missing) {
    spdlog::warn("scaling {}: trunk checkpoint {} is missing; phi {} compresses from scratch",
                 h.label, *b.missing, phi);
    store.event("scaling.branch_missing",
                {{"phi", phi}, {"trunk_job", b.trunk_job}, {"path", *b.missing}},
                {.study = ctx_.study_id});
  }
  const JobRef job = store.ensure_job(b.applied_to(job_at_phi(h.spec, phi)), kPriorityScaling,
                                      stage_id, h.id, "scaling");
  if (b.start) store.event("scaling.branch", b.detail, {.study = ctx_.study_id, .job = job.id});
}

bool ScalingController::replace_failed_branches(Store& store, std::int64_t stage_id,
                                                const BisectedHistory& h) {
  bool replaced = false;
  for (const StageJobs::FailedJob& f : store.stage_jobs().failed(stage_id, h.id)) {
    if (!is_branched(f.spec)) continue;
    const double phi = f.spec["protocol"]["phi"].get<double>();
    const JobRef job =
        store.ensure_job(job_at_phi(h.spec, phi), kPriorityScaling, stage_id, h.id, "scaling");
    if (!job.created) continue;
    store.event("scaling.branch_fallback", {{"phi", phi}, {"failed_job", f.id}},
                {.study = ctx_.study_id, .job = job.id});
    spdlog::warn("scaling {}: branched packing at phi {} failed; compressing it from scratch",
                 h.label, phi);
    replaced = true;
  }
  return replaced;
}

namespace {

// One mode's fit of the points, or why there is none: status ok, failed or too_few_points.
struct ModeFit {
  std::string status;
  ScalingFit fit;
};

ModeFit fit_mode(const std::vector<ScalingPoint>& pts, bool fixed, double phi_c, double bracket_lo,
                 int min_points) {
  ModeFit m;
  if (static_cast<int>(pts.size()) < min_points) {
    m.status = "too_few_points";
    m.fit.message = fmt::format("{} jammed packings, min_points is {}", pts.size(), min_points);
    return m;
  }
  // phi_c cannot lie below a probe that relaxed unjammed: a free optimum there is a
  // finite-size wobble of the fit.
  m.fit = fixed ? fit_scaling(pts, phi_c, phi_c) : fit_scaling_above(pts, bracket_lo, phi_c);
  m.status = m.fit.ok ? "ok" : "failed";
  return m;
}

void log_fit(const std::string& label, const char* mode, const ModeFit& m, std::size_t points) {
  const ScalingFit& f = m.fit;
  if (m.status == "ok")
    spdlog::info(
        "fit {} (phi_c {}): phi_c={:.5f}±{:.1g} Z_c={:.3f}±{:.2g} alpha={:.3f}±{:.2g} "
        "beta={:.3f}±{:.2g} ({} points)",
        label, mode, f.phi_c, f.phi_c_se, f.z_c, f.z_c_se, f.alpha, f.alpha_se, f.beta, f.beta_se,
        points);
  else
    spdlog::warn("fit {} (phi_c {}): {}: {}", label, mode, m.status, f.message);
}

}  // namespace

ScalingController::FitPoints ScalingController::fit_points(Store& store, std::int64_t history_id,
                                                           const std::string& label, double phi_c) {
  const Stage* bis = ctx_.study->stage(stage_.scaling.bisection);
  FitPoints out;
  // Every jammed packing of the history above the bisection's phi_c: the scaling points and
  // the bisection's own jammed probes, which are packings of the same compression. At
  // N ~ 1e3 the six scaling points alone leave Z_c to single-packing noise.
  for (const auto& k : store.scaling_store().packings_above(history_id, phi_c)) {
    if (!bis->bisection.jammed.is_jammed(k.classification, k.pressure)) {
      // Unjammed above phi_c: it contradicts the bracket. Left out of the fit, but recorded,
      // so that status, report and v_table count it (near phi_c jamming is probabilistic).
      store.event("history.contradiction",
                  {{"history", history_id},
                   {"label", label},
                   {"phi", k.phi.value_or(NAN)},
                   {"phi_c", phi_c},
                   {"classification", k.classification.value_or("")},
                   {"pressure", k.pressure.value_or(NAN)}},
                  {.study = ctx_.study_id, .job = k.job});
      continue;
    }
    if (!k.phi || !k.z) continue;
    // A jammed packing without a pressure (the classification alone said so) fits as P = 0.
    const double pressure = k.pressure.value_or(0);
    out.points.push_back({*k.phi, pressure, *k.z});
    out.used.push_back({*k.phi, pressure, *k.z, k.job});
  }
  return out;
}

void ScalingController::fit(Store& store, std::int64_t stage_id, std::int64_t history_id,
                            const std::string& label, double phi_c, double bracket_lo) {
  const FitPoints pts = fit_points(store, history_id, label, phi_c);
  const std::size_t n = pts.points.size();
  for (const char* mode : {"free", "fixed"}) {
    ModeFit m = fit_mode(pts.points, std::string(mode) == "fixed", phi_c, bracket_lo,
                         stage_.scaling.min_points);
    store.scaling_store().save_fit(stage_id, history_id, mode, m.status, m.fit, static_cast<int>(n),
                                   pts.used);
    store.event("fit." + m.status, {{"history", label}, {"mode", mode}, {"points", n}},
                {.study = ctx_.study_id});
    log_fit(label, mode, m, n);
  }
}

int ScalingController::expected_more_jobs(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  std::int64_t bis_stage = ctx_.stage_ids.at(stage_.scaling.bisection);
  int more = 0;
  for (const auto& h : store.scaling_store().histories(bis_stage)) {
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
