#include "control/bisection_controller.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "study/job_builder.hpp"
#include "util/canonical_json.hpp"
#include "util/clock.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {

BisectionController::BisectionController(const StudyContext& ctx, const Stage& stage)
    : ctx_(ctx), stage_(stage) {
  const auto& b = stage.bisection;
  params_ = {b.lo, b.hi, b.tolerance, b.max_probes, b.probes_per_round, b.verify_bracket};
}

std::vector<BisectionController::Row> BisectionController::load(Store& store, std::int64_t stage_id,
                                                                bool running_only) {
  std::vector<Row> rows;
  Statement q(store.db(),
              "SELECT b.id, b.history_id, b.lo, b.hi, b.probes, b.round, b.status, b.phi_c,"
              " b.anomalies, b.message, h.spec, h.label FROM bisections b"
              " JOIN histories h ON h.id=b.history_id WHERE h.stage_id=?"
              " AND (? = 0 OR b.status='running') ORDER BY b.id");
  q.bind(1, stage_id).bind(2, running_only ? 1 : 0);
  while (q.step()) {
    Row r;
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
    r.history_spec = orch::probe_history(stage_, nlohmann::json::parse(q.text(10)));
    r.label = q.text(11);
    rows.push_back(std::move(r));
  }
  return rows;
}

void BisectionController::save(Store& store, const Row& r) {
  Statement(store.db(),
            "UPDATE bisections SET lo=?, hi=?, probes=?, round=?, status=?, phi_c=?, anomalies=?,"
            " message=?, updated_at=? WHERE id=?")
      .bind(1, r.state.lo)
      .bind(2, r.state.hi)
      .bind(3, r.state.probes)
      .bind(4, r.state.round)
      .bind(5, r.state.status)
      .bind(6, r.state.phi_c)
      .bind(7, r.state.anomalies)
      .bind(8, r.state.message.empty() ? std::optional<std::string>() : r.state.message)
      .bind(9, now_iso())
      .bind(10, r.id)
      .run();
}

std::vector<double> branch_marks(double lo, double hi) {
  std::vector<double> marks;
  for (int i = 0; i < kBranchMarks; ++i)
    marks.push_back(round_phi(lo + (hi - lo) * i / kBranchMarks));
  return marks;
}

namespace {
bool is_branched(const nlohmann::json& spec) {
  auto kind = get_dotted(spec, "protocol.start.kind");
  return kind && kind->is_string() && kind->get<std::string>() == "checkpoint";
}
}  // namespace

nlohmann::json BisectionController::trunk_spec(const Row& row) const {
  nlohmann::json j = job_at_phi(row.history_spec, round_phi(params_.hi));
  std::vector<double> marks = branch_marks(params_.lo, params_.hi);
  if (auto old = get_dotted(j, "protocol.checkpoint_phi"); old && old->is_array())
    for (const auto& m : *old)
      if (m.is_number()) marks.push_back(m.get<double>());
  std::sort(marks.begin(), marks.end());
  marks.erase(std::unique(marks.begin(), marks.end()), marks.end());
  set_dotted(j, "protocol.checkpoint_phi", marks);
  return canonicalize(j);
}

nlohmann::json BisectionController::probe_spec(Store& store, const Row& row, double phi,
                                               nlohmann::json* branch) const {
  if (!stage_.bisection.branching) return job_at_phi(row.history_spec, phi);
  if (round_phi(phi) == round_phi(params_.hi)) return trunk_spec(row);
  nlohmann::json scratch = job_at_phi(row.history_spec, phi);
  Statement q(store.db(),
              "SELECT j.id, j.state, r.raw, a.work_dir FROM jobs j LEFT JOIN results r"
              " ON r.job_id=j.id LEFT JOIN attempts a ON a.id=r.attempt_id WHERE j.hash=?");
  q.bind(1, canonical_hash(trunk_spec(row)));
  if (!q.step() || q.text(1) != "done" || q.is_null(2) || q.is_null(3)) return scratch;
  std::int64_t trunk_job = q.int64(0);
  nlohmann::json raw = nlohmann::json::parse(q.text(2), nullptr, false);
  std::filesystem::path dir = q.text(3);
  if (!raw.is_object() || !raw.contains("checkpoints") || !raw["checkpoints"].is_array())
    return scratch;
  // The checkpoint with the largest phi below the target (its phi is the state's actual phi,
  // at or just above the mark), whose file is still there.
  const nlohmann::json* best = nullptr;
  for (const auto& c : raw["checkpoints"]) {
    if (!c.is_object() || !c.contains("phi") || !c["phi"].is_number() || !c.contains("path") ||
        !c["path"].is_string())
      continue;
    double cphi = c["phi"].get<double>();
    if (cphi >= phi) continue;
    if (best && (*best)["phi"].get<double>() >= cphi) continue;
    best = &c;
  }
  if (!best) return scratch;
  std::filesystem::path file = (*best)["path"].get<std::string>();
  if (file.is_relative()) file = dir / file;
  file = std::filesystem::absolute(file).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    spdlog::warn("bisection {}: trunk checkpoint {} is missing; phi {} compresses from scratch",
                 row.label, file.string(), phi);
    store.event("bisection.branch_missing",
                {{"phi", phi}, {"trunk_job", trunk_job}, {"path", file.string()}},
                {.study = ctx_.study_id, .bisection = row.id});
    return scratch;
  }
  set_dotted(scratch, "protocol.start",
             nlohmann::json{{"kind", "checkpoint"}, {"path", file.string()}});
  if (branch)
    *branch = {{"phi", phi},
               {"trunk_job", trunk_job},
               {"checkpoint_phi", (*best)["phi"]},
               {"checkpoint_step", best->value("step", nlohmann::json())},
               {"path", file.string()}};
  return canonicalize(scratch);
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
    Statement(store.db(),
              "INSERT OR IGNORE INTO bisection_probes(bisection_id, round, phi, job_id)"
              " VALUES (?, ?, ?, ?)")
        .bind(1, row.id)
        .bind(2, round)
        .bind(3, phi)
        .bind(4, job.id)
        .run();
  }
}

void BisectionController::start(Store& store, std::int64_t stage_id) {
  for (const auto& combo : stage_.combinations) {
    HistorySpec h = make_history(*ctx_.study, combo);
    std::int64_t hid = store.ensure_history(stage_id, h);
    Statement exists(store.db(), "SELECT 1 FROM bisections WHERE history_id=?");
    exists.bind(1, hid);
    if (exists.step()) continue;
    RoundOutcome out = start_bisection(params_);
    Statement(store.db(),
              "INSERT INTO bisections(history_id, lo, hi, tolerance, max_probes, probes, round,"
              " status, phi_c, message, updated_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
        .bind(1, hid)
        .bind(2, out.state.lo)
        .bind(3, out.state.hi)
        .bind(4, params_.tolerance)
        .bind(5, params_.max_probes)
        .bind(6, out.state.probes)
        .bind(7, out.state.round)
        .bind(8, out.state.status)
        .bind(9, out.state.phi_c)
        .bind(10, out.state.message.empty() ? std::optional<std::string>() : out.state.message)
        .bind(11, now_iso())
        .run();
    Row row;
    row.id = store.db().last_insert_id();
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
    add_round(store, row, stage_id, out.state.round, out.next_round);
  }
  store.set_stage_status(stage_id, "active");
}

bool BisectionController::replace_failed_branches(Store& store, const Row& row,
                                                  std::int64_t stage_id,
                                                  const std::vector<ProbeRow>& probes) {
  ProbeStore ps(store.db());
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

bool BisectionController::read_round(Store& store, const Row& row, std::vector<ProbeRow>& probes,
                                     std::vector<Probe>& round, std::vector<Probe>& earlier) {
  ProbeStore ps(store.db());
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
  std::vector<ProbeRow> probes = ProbeStore(store.db()).probes(row.id);
  // A branched probe that failed (its checkpoint vanished before it ran, or it crashed) is
  // replaced by the same phi compressed from scratch: a missing trunk never fails the study.
  if (replace_failed_branches(store, row, stage_id, probes))
    return advance(store, row, stage_id);  // the replacements may be done already
  std::vector<Probe> round, earlier;
  if (!read_round(store, row, probes, round, earlier)) return false;
  const int applied_round = row.state.round;
  RoundOutcome out = apply_round(params_, row.state, round, earlier);
  for (auto i : out.anomalous)
    ProbeStore(store.db()).mark_anomaly(row.id, applied_round, round[i].phi);
  const int new_anomalies = out.state.anomalies - row.state.anomalies;
  row.state = out.state;
  save(store, row);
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
