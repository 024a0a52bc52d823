#include "control/bisection_controller.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "study/job_builder.hpp"
#include "util/clock.hpp"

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
    r.history_spec = nlohmann::json::parse(q.text(10));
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

void BisectionController::add_round(Store& store, const Row& row, std::int64_t stage_id, int round,
                                    const std::vector<double>& phis) {
  for (double phi : phis) {
    auto job = store.ensure_job(job_at_phi(row.history_spec, phi), kPriorityProbe, stage_id,
                                row.history_id, "probe");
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
    row.history_spec = h.spec;
    row.label = h.label;
    store.event("bisection.started",
                {{"history", h.label},
                 {"lo", params_.lo},
                 {"hi", params_.hi},
                 {"tolerance", params_.tolerance}},
                {.study = ctx_.study_id, .bisection = row.id});
    add_round(store, row, stage_id, out.state.round, out.next_round);
  }
  store.set_stage_status(stage_id, "active");
}

bool BisectionController::advance(Store& store, Row& row, std::int64_t stage_id) {
  struct P {
    double phi;
    std::int64_t job;
    std::optional<std::int64_t> jammed;
    std::string state;
    int round;
  };
  std::vector<P> probes;
  Statement q(store.db(),
              "SELECT p.phi, p.job_id, p.jammed, j.state, p.round FROM bisection_probes p"
              " JOIN jobs j ON j.id=p.job_id WHERE p.bisection_id=? ORDER BY p.round, p.phi");
  q.bind(1, row.id);
  while (q.step())
    probes.push_back(
        {q.real(0), q.int64(1), q.opt_int64(2), q.text(3), static_cast<int>(q.int64(4))});

  std::vector<Probe> round, earlier;
  for (auto& p : probes) {
    if (p.round > row.state.round) continue;
    if (p.round == row.state.round && (p.state == "pending" || p.state == "running")) return false;
    if (p.round == row.state.round && !p.jammed && p.state == "done") {
      auto r = store.result(p.job);
      bool jammed = r && stage_.bisection.jammed.is_jammed(r->classification, r->pressure);
      p.jammed = jammed ? 1 : 0;
      Statement(store.db(),
                "UPDATE bisection_probes SET jammed=? WHERE bisection_id=? AND round=? AND phi=?")
          .bind(1, *p.jammed)
          .bind(2, row.id)
          .bind(3, p.round)
          .bind(4, p.phi)
          .run();
    }
    Probe pr{p.phi, p.jammed ? std::optional<bool>(*p.jammed != 0) : std::nullopt};
    (p.round == row.state.round ? round : earlier).push_back(pr);
  }
  int applied_round = row.state.round;
  RoundOutcome out = apply_round(params_, row.state, round, earlier);
  for (auto i : out.anomalous) {
    Statement(store.db(),
              "UPDATE bisection_probes SET anomaly=1 WHERE bisection_id=? AND round=? AND phi=?")
        .bind(1, row.id)
        .bind(2, applied_round)
        .bind(3, round[i].phi)
        .run();
  }
  int new_anomalies = out.state.anomalies - row.state.anomalies;
  row.state = out.state;
  save(store, row);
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
