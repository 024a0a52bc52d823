#include "control/ensemble_analysis.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <map>
#include <regex>

#include "logic/fit_bootstrap.hpp"
#include "logic/fit_quality.hpp"
#include "logic/jamming_probability.hpp"
#include "logic/pooled_fit.hpp"
#include "logic/seed_statistics.hpp"
#include "store/analysis_store.hpp"
#include "util/canonical_json.hpp"

namespace jamlab::orch {
namespace {

bool held_on_bound(const FitRow& f) {
  return f.message.rfind("phi_c held", 0) == 0;
}

// Bootstrap and verdict for one history's fits, once both are written.
void assess_history(AnalysisStore& as, const HistoryEstimate& h, const std::vector<FitRow>& rows) {
  if (rows.empty()) return;
  bool pending = false;
  for (const auto& r : rows) pending = pending || !r.assessed;
  if (!pending) return;
  std::optional<ScalingFit> free, fixed;
  bool on_bound = false;
  std::vector<ScalingPoint> points;
  for (const auto& r : rows) {
    if (r.mode == "free") free = r.fit, on_bound = held_on_bound(r);
    if (r.mode == "fixed") fixed = r.fit;
    if (points.empty()) points = r.points;
  }
  FitQuality q = assess_fits(free, fixed, h.lo, h.hi, on_bound, as.unsettled(h.id));
  const double phi_c = h.phi_c.value_or(h.lo);
  for (const auto& r : rows) {
    FitAssessment a;
    a.quality = !(free && free->ok) && !(fixed && fixed->ok) ? "failed"
                : q.ill_conditioned                          ? "ill-conditioned"
                                                             : "consistent";
    a.causes = q.causes;
    if (r.fit.ok) {
      ScalingFitter fitter = [&](const std::vector<ScalingPoint>& p) {
        return r.mode == "fixed" ? fit_scaling(p, phi_c, phi_c) : fit_scaling_above(p, h.lo, phi_c);
      };
      a.boot = bootstrap_fit({r.points}, fitter, kBootstrapReplicates,
                             static_cast<std::uint64_t>(h.id) * 2 + (r.mode == "free"));
    }
    as.set_fit_assessment(h.id, r.mode, a);
  }
  if (q.ill_conditioned) spdlog::warn("fit {}: {}", h.label, q.causes);
}

// What an ensemble row computes, named in its fingerprint: a row another version of the
// analysis wrote (older binaries wrote none, and no pooled free fit) is recomputed.
constexpr const char* kEnsembleAnalysis = "pooled-both-forms;unsettled;";

std::string fingerprint(const std::vector<HistoryEstimate>& members, AnalysisStore& as,
                        const std::map<std::int64_t, std::vector<FitRow>>& fits_of,
                        std::vector<std::vector<PackingOutcome>>& probes,
                        std::vector<std::vector<FitRow>>& fits) {
  std::string s = kEnsembleAnalysis;
  for (const auto& h : members) {
    probes.push_back(as.probe_outcomes(h.id));
    fits.push_back(fits_of.at(h.id));
    s += fmt::format("{}:{}:{}:{}:{}:{};", h.id, h.status, h.phi_c.value_or(-1),
                     probes.back().size(), fits.back().size(), h.contradictions);
  }
  return s;
}

}  // namespace

std::string ensemble_key(const nlohmann::json& history_spec) {
  nlohmann::json j = history_spec;
  if (j.contains("scene") && j["scene"].is_object()) j["scene"].erase("seed");
  return canonical_dump(j);
}

std::string ensemble_label(const std::string& history_label) {
  static const std::regex seed_word(R"((^|\s)seed=\S+)");
  std::string s = std::regex_replace(history_label, seed_word, "");
  return s.empty() ? "all" : s;
}

namespace {

// One seed's outcomes: its probes, and its scaling packings judged by the stage's criterion.
void add_members(EnsembleRow& e, const std::vector<HistoryEstimate>& members,
                 const std::vector<std::vector<PackingOutcome>>& probes, AnalysisStore& as,
                 const Stage& stage, std::vector<double>& phis,
                 std::vector<LabelledProbe>& labelled) {
  e.seeds = nlohmann::json::array();
  for (std::size_t i = 0; i < members.size(); ++i) {
    const auto& h = members[i];
    e.members.push_back(h.id);
    e.contradictions += h.contradictions;
    nlohmann::json seed = h.spec.contains("scene") ? h.spec["scene"].value("seed", nlohmann::json())
                                                   : nlohmann::json();
    e.seeds.push_back({{"seed", seed},
                       {"history_id", h.id},
                       {"phi_c", h.phi_c ? nlohmann::json(*h.phi_c) : nlohmann::json()}});
    if (h.phi_c) phis.push_back(*h.phi_c);
    for (const auto& p : probes[i]) labelled.push_back({p.phi, p.jammed, static_cast<int>(h.id)});
    for (const auto& r : as.scaling_results(h.id))
      labelled.push_back({r.phi, stage.bisection.jammed.is_jammed(r.classification, r.pressure),
                          static_cast<int>(h.id)});
  }
}

// Pooled scaling in both forms, each resampled over seeds and then packings, and the verdict
// on the pair (logic/pooled_fit.hpp).
void pooled_fit(EnsembleRow& e, const std::vector<HistoryEstimate>& members,
                const std::vector<std::vector<FitRow>>& fits, AnalysisStore& as) {
  if (!e.phi_c_mean) return;
  std::vector<SeedPackings> seeds;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (!members[i].phi_c) continue;
    for (const auto& r : fits[i])
      if (r.mode == "fixed" && !r.points.empty())
        seeds.push_back({*members[i].phi_c, members[i].lo, members[i].hi, r.points});
  }
  const std::optional<PooledFits> p = fit_pooled(seeds, *e.phi_c_mean);
  if (!p) return;
  const double pc = p->phi_c, lo = p->lo;
  const auto seed = static_cast<std::uint64_t>(members.front().id);
  e.fit = p->fixed, e.free_fit = p->free;
  e.fit_status = p->fixed.ok ? "ok" : "failed", e.fit_message = p->fixed.message;
  e.free_fit_status = p->free.ok ? "ok" : "failed", e.free_fit_message = p->free.message;
  e.fit_bracket = std::make_pair(p->lo, p->hi);
  // The pooled fit rests on every seed's packings: a seed cut off by relax.max_steps
  // unsettles it as it does its own.
  int unsettled = 0;
  for (const auto& h : members) unsettled += h.phi_c && as.unsettled(h.id).any();
  std::string causes = p->quality.causes;
  if (unsettled > 0)
    causes += (causes.empty() ? "" : "; ") +
              fmt::format(
                  "{} of {} seeds rest on packings stopped at relax.max_steps "
                  "unconverged (see per history)",
                  unsettled, members.size());
  e.fit_quality = !p->fixed.ok && !p->free.ok                   ? "failed"
                  : p->quality.ill_conditioned || unsettled > 0 ? "ill-conditioned"
                                                                : "consistent";
  e.fit_causes = causes;
  if (p->fixed.ok)
    e.boot = bootstrap_fit(
        p->groups, [pc](const auto& pts) { return fit_scaling(pts, pc, pc); }, kBootstrapReplicates,
        seed);
  if (p->free.ok)
    e.free_boot = bootstrap_fit(
        p->groups, [lo, pc](const auto& pts) { return fit_scaling_above(pts, lo, pc); },
        kBootstrapReplicates, seed + 1);
}

// The ensemble's row, recomputed only when the work it comes from changed.
void update_ensemble(AnalysisStore& as, const Stage& stage, std::int64_t stage_id,
                     const std::string& key, const std::vector<HistoryEstimate>& members,
                     const std::map<std::int64_t, std::vector<FitRow>>& fits_of) {
  std::vector<std::vector<PackingOutcome>> probes;
  std::vector<std::vector<FitRow>> fits;
  EnsembleRow e;
  e.stage_id = stage_id;
  e.key = key;
  e.fingerprint = fingerprint(members, as, fits_of, probes, fits);
  if (as.ensemble_fingerprint(stage_id, key) == e.fingerprint) return;
  e.label = ensemble_label(members.front().label);
  std::vector<double> phis;
  std::vector<LabelledProbe> labelled;
  add_members(e, members, probes, as, stage, phis, labelled);
  SeedSummary ss = summarize_seeds(phis);
  e.n_seeds = ss.n;
  if (ss.n > 0) e.phi_c_mean = ss.mean;
  if (ss.n > 1) e.phi_c_sd = ss.sd, e.phi_c_se = ss.se, e.phi_c_ci68 = ss.ci68;
  e.n_probes = static_cast<int>(labelled.size());
  JammingWindow w = fit_jamming_window(labelled, stage.bisection.tolerance);
  e.window_message = w.message;
  if (w.ok) {
    e.phi_half = w.phi_half, e.phi_half_se = w.phi_half_se, e.phi_half_ci68 = w.phi_half_ci68;
    e.window_width = w.width, e.window_unresolved = w.unresolved;
  }
  pooled_fit(e, members, fits, as);
  as.upsert_ensemble(e);
}

}  // namespace

void EnsembleAnalysis::reconcile(Store& store) {
  AnalysisStore as = store.analysis_store();
  for (std::int64_t stage_id : as.bisection_stages(ctx_.study_id)) {
    const Stage* stage = ctx_.study->stage(as.stage_name(stage_id));
    if (!stage) continue;
    std::map<std::string, std::vector<HistoryEstimate>> groups;
    // Each history's fits are read once a pass, for the verdict and for the fingerprint.
    std::map<std::int64_t, std::vector<FitRow>> fits_of;
    // Running histories count too: every ensemble then gets its row at the first pass, in key
    // order, so its id does not depend on which history happens to finish first.
    for (auto& h : as.histories(stage_id)) {
      fits_of[h.id] = as.fits(h.id);
      assess_history(as, h, fits_of[h.id]);
      groups[ensemble_key(h.spec)].push_back(std::move(h));
    }
    for (const auto& [key, members] : groups)
      update_ensemble(as, *stage, stage_id, key, members, fits_of);
  }
}

}  // namespace jamlab::orch
