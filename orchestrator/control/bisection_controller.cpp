#include "control/bisection_controller.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "study/job_builder.hpp"
#include "util/canonical_json.hpp"

namespace jamlab::orch {

BisectionController::BisectionController(const StudyContext& ctx, const Stage& stage)
    : ctx_(ctx), stage_(stage) {
  const auto& b = stage.bisection;
  params_ = {b.lo, b.hi, b.tolerance, b.max_probes, b.probes_per_round, b.verify_bracket};
}

std::vector<BisectionController::Row> BisectionController::load(Store& store, std::int64_t stage_id,
                                                                bool running_only) {
  std::vector<Row> rows = store.bisection_store().of_stage(stage_id, running_only);
  for (auto& r : rows) r.history_spec = orch::probe_history(stage_, std::move(r.history_spec));
  return rows;
}

nlohmann::json BisectionController::trunk_spec(const Row& row) const {
  return orch::trunk_spec(row.history_spec, stage_.bisection);
}

nlohmann::json BisectionController::probe_spec(Store& store, const Row& row, double phi,
                                               nlohmann::json* branch) const {
  if (!stage_.bisection.branching) return job_at_phi(row.history_spec, phi);
  if (round_phi(phi) == round_phi(params_.hi)) return trunk_spec(row);
  const TrunkBranch b = branch_from_trunk(store, trunk_spec(row), phi);
  if (b.missing) {
    spdlog::warn("bisection {}: trunk checkpoint {} is missing; phi {} compresses from scratch",
                 row.label, *b.missing, phi);
    store.event("bisection.branch_missing",
                {{"phi", phi}, {"trunk_job", b.trunk_job}, {"path", *b.missing}},
                {.study = ctx_.study_id, .bisection = row.id});
  }
  if (branch && b.start) *branch = b.detail;
  return b.applied_to(job_at_phi(row.history_spec, phi));
}

void BisectionController::add_round(Store& store, const Row& row, std::int64_t stage_id, int round,
                                    const std::vector<double>& phis) {
  for (double phi : phis) {
    nlohmann::json branch;
    auto job = store.ensure_job(probe_spec(store, row, phi, &branch), kPriorityProbe, stage_id,
                                row.history_id, "probe");
    if (!branch.is_null())
      store.event("bisection.branch", branch,
                  {.study = ctx_.study_id, .job = job.id, .bisection = row.id});
    store.probe_store().add(row.id, round, phi, job.id);
  }
}

void BisectionController::start(Store& store, std::int64_t stage_id) {
  for (const auto& combo : stage_.combinations) {
    HistorySpec h = make_history(*ctx_.study, combo);
    std::int64_t hid = store.ensure_history(stage_id, h);
    if (store.bisection_store().exists(hid)) continue;
    RoundOutcome out = start_bisection(params_);
    Row row;
    row.id = store.bisection_store().create(hid, out.state, params_);
    row.history_id = hid;
    row.state = out.state;
    row.history_spec = orch::probe_history(stage_, h.spec);
    row.label = h.label;
    store.event("bisection.started",
                {{"history", h.label},
                 {"lo", params_.lo},
                 {"hi", params_.hi},
                 {"tolerance", params_.tolerance}},
                {.study = ctx_.study_id, .bisection = row.id});
    // Without verify_bracket no probe of the first round sits at hi: the trunk runs beside it.
    if (stage_.bisection.branching && !params_.verify_bracket)
      store.ensure_job(trunk_spec(row), kPriorityProbe, stage_id, row.history_id, "probe");
    std::vector<double> first = out.next_round;
    if (stage_.bisection.branch_lo)  // lo waits for the trunk (advance adds it)
      std::erase_if(first, [&](double phi) { return round_phi(phi) == round_phi(params_.lo); });
    add_round(store, row, stage_id, out.state.round, first);
  }
  store.set_stage_status(stage_id, "active");
}

bool BisectionController::replace_failed_branches(Store& store, const Row& row,
                                                  std::int64_t stage_id,
                                                  const std::vector<ProbeRow>& probes) {
  ProbeStore ps = store.probe_store();
  bool replaced = false;
  for (const auto& p : probes) {
    if (p.round != row.state.round || p.job_state != "failed") continue;
    if (!is_branched(nlohmann::json::parse(p.job_spec))) continue;
    auto job = store.ensure_job(job_at_phi(row.history_spec, p.phi), kPriorityProbe, stage_id,
                                row.history_id, "probe");
    if (job.id == p.job) continue;
    ps.set_job(row.id, p.round, p.phi, job.id);
    store.event("bisection.branch_fallback", {{"phi", p.phi}, {"failed_job", p.job}},
                {.study = ctx_.study_id, .job = job.id, .bisection = row.id});
    spdlog::warn("bisection {}: branched probe at phi {} failed; compressing it from scratch",
                 row.label, p.phi);
    replaced = true;
  }
  return replaced;
}

bool BisectionController::add_deferred_lo(Store& store, const Row& row, std::int64_t stage_id,
                                          const std::vector<ProbeRow>& probes) {
  if (!stage_.bisection.branch_lo || row.state.round != 0) return false;
  const double lo = round_phi(params_.lo);
  for (const auto& p : probes)
    if (p.round == 0 && round_phi(p.phi) == lo) return false;
  // The trunk is done (or failed, and then lo compresses from scratch): branch lo from it.
  add_round(store, row, stage_id, 0, {params_.lo});
  return true;
}

bool BisectionController::read_round(Store& store, const Row& row, std::vector<ProbeRow>& probes,
                                     std::vector<Probe>& round, std::vector<Probe>& earlier) {
  ProbeStore ps = store.probe_store();
  for (auto& p : probes) {
    if (p.round > row.state.round) continue;
    const bool current = p.round == row.state.round;
    if (current && (p.job_state == "pending" || p.job_state == "running")) return false;
    if (current && !p.jammed && p.job_state == "done") {
      auto r = store.result(p.job);
      bool jammed = r && stage_.bisection.jammed.is_jammed(r->classification, r->pressure);
      p.jammed = jammed ? 1 : 0;
      ps.set_jammed(row.id, p.round, p.phi, jammed);
    }
    Probe pr{p.phi, p.jammed ? std::optional<bool>(*p.jammed != 0) : std::nullopt};
    (current ? round : earlier).push_back(pr);
  }
  return true;
}

void BisectionController::report_round(Store& store, const Row& row, int applied_round,
                                       int new_anomalies) {
  nlohmann::json detail = {{"round", applied_round},     {"lo", row.state.lo},
                           {"hi", row.state.hi},         {"width", row.state.hi - row.state.lo},
                           {"probes", row.state.probes}, {"status", row.state.status}};
  if (row.state.phi_c) detail["phi_c"] = *row.state.phi_c;
  if (!row.state.message.empty()) detail["message"] = row.state.message;
  store.event("bisection.round", detail, {.study = ctx_.study_id, .bisection = row.id});
  if (new_anomalies > 0) {
    store.event("bisection.anomaly", {{"round", applied_round}, {"pairs", new_anomalies}},
                {.study = ctx_.study_id, .bisection = row.id});
    spdlog::warn("bisection {}: non-monotone answer in round {} (jammed below an unjammed probe)",
                 row.label, applied_round);
  }
  if (row.state.status == "running")
    spdlog::info("bisection {}: phi_c in [{:.6f}, {:.6f}] (width {:.2g}), {}/{} probes", row.label,
                 row.state.lo, row.state.hi, row.state.hi - row.state.lo, row.state.probes,
                 params_.max_probes);
  else
    spdlog::info("bisection {}: {}{} bracket [{:.6f}, {:.6f}]{}", row.label, row.state.status,
                 row.state.phi_c ? fmt::format(", phi_c = {:.6f},", *row.state.phi_c) : "",
                 row.state.lo, row.state.hi,
                 row.state.message.empty() ? "" : " (" + row.state.message + ")");
}

bool BisectionController::advance(Store& store, Row& row, std::int64_t stage_id) {
  if (stage_.bisection.branching) {
    // The next round branches from the trunk: wait for it (it is the hi probe of the first
    // round with verify_bracket, otherwise a job of its own).
    std::string st = store.job_state_by_hash(canonical_hash(trunk_spec(row)));
    if (st == "pending" || st == "running") return false;
  }
  std::vector<ProbeRow> probes = store.probe_store().probes(row.id);
  if (add_deferred_lo(store, row, stage_id, probes)) return advance(store, row, stage_id);
  // A branched probe that failed (its checkpoint vanished before it ran, or it crashed) is
  // replaced by the same phi compressed from scratch: a missing trunk never fails the study.
  if (replace_failed_branches(store, row, stage_id, probes))
    return advance(store, row, stage_id);  // the replacements may be done already
  std::vector<Probe> round, earlier;
  if (!read_round(store, row, probes, round, earlier)) return false;
  const int applied_round = row.state.round;
  RoundOutcome out = apply_round(params_, row.state, round, earlier);
  for (auto i : out.anomalous)
    store.probe_store().mark_anomaly(row.id, applied_round, round[i].phi);
  const int new_anomalies = out.state.anomalies - row.state.anomalies;
  row.state = out.state;
  store.bisection_store().save(row.id, row.state);
  report_round(store, row, applied_round, new_anomalies);
  add_round(store, row, stage_id, row.state.round, out.next_round);
  return row.state.status == "running";
}

void BisectionController::reconcile(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  if (store.stage_status(stage_id) == "pending") start(store, stage_id);
  if (store.stage_status(stage_id) == "done") return;
  bool running = false;
  for (auto& row : load(store, stage_id, true)) {
    while (advance(store, row, stage_id)) {
    }
    running = running || row.state.status == "running";
  }
  if (!running) store.set_stage_status(stage_id, "done");
}

int BisectionController::expected_more_jobs(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  if (store.stage_status(stage_id) == "pending")
    return static_cast<int>(stage_.combinations.size()) * std::min(params_.max_probes, 12);
  int more = 0;
  for (const auto& row : load(store, stage_id, true)) {
    double w = row.state.hi - row.state.lo;
    int halvings =
        w > params_.tolerance ? static_cast<int>(std::ceil(std::log2(w / params_.tolerance))) : 0;
    more += std::max(0, std::min(halvings, params_.max_probes - row.state.probes));
  }
  return more;
}

}  // namespace jamlab::orch
