#pragma once
// The database side of the estimates derived from finished work: per-history fit quality and
// bootstrap intervals, and per-ensemble (seed-averaged) phi_c and scaling (migration 008).
// Derived rows are recomputed whenever what they were computed from changes.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "db/db.hpp"
#include "logic/fit_bootstrap.hpp"
#include "logic/fit_quality.hpp"
#include "logic/power_law_fit.hpp"

namespace jamlab::orch {

struct HistoryEstimate {
  std::int64_t id = 0;
  std::string label;
  nlohmann::json spec;
  std::string status;  // the bisection's
  std::optional<double> phi_c;
  double lo = 0, hi = 0;
  int contradictions = 0;  // bisection anomalies plus history.contradiction events
};

struct PackingOutcome {
  double phi = 0;
  bool jammed = false;
};

struct FitRow {
  std::string mode;    // free | fixed
  std::string status;  // ok, too_few_points, failed
  std::string message;
  ScalingFit fit;
  std::vector<ScalingPoint> points;
  bool assessed = false;  // quality already written
};

struct FitAssessment {
  std::string quality;  // consistent | ill-conditioned
  std::string causes;
  BootstrapFit boot;
};

struct EnsembleRow {
  std::int64_t stage_id = 0;
  std::string key, label, fingerprint;
  nlohmann::json seeds;  // [{seed, history_id, phi_c}, ...]
  std::vector<std::int64_t> members;
  int n_seeds = 0;
  std::optional<double> phi_c_mean, phi_c_sd, phi_c_se, phi_c_ci68;
  std::optional<double> phi_half, phi_half_se, phi_half_ci68, window_width;
  bool window_unresolved = false;
  std::string window_message;
  int n_probes = 0;
  // The pooled fit, phi_c fixed at phi_c_mean and phi_c free, and the verdict on the pair.
  std::string fit_status, fit_message;
  std::optional<ScalingFit> fit;
  BootstrapFit boot;
  std::string free_fit_status, free_fit_message;
  std::optional<ScalingFit> free_fit;
  BootstrapFit free_boot;
  std::optional<std::pair<double, double>> fit_bracket;  // the seeds' common bracket, shifted
  std::string fit_quality, fit_causes;
  int contradictions = 0;
};

class AnalysisStore {
 public:
  explicit AnalysisStore(Db& db) : db_(db) {}

  std::vector<std::int64_t> bisection_stages(std::int64_t study_id);
  // The scaling stage that fits this bisection stage's histories, if any.
  std::optional<std::int64_t> scaling_stage_of(std::int64_t study_id,
                                               const std::string& bisection_stage_name);
  std::string stage_name(std::int64_t stage_id);
  std::vector<HistoryEstimate> histories(std::int64_t bisection_stage_id);
  // Bisection probes with an answer, then the history's scaling packings; `jammed` from the
  // probe table, or for scaling packings the stage's criterion applied by the caller's
  // classifier.
  std::vector<PackingOutcome> probe_outcomes(std::int64_t history_id);
  struct ScalingResult {
    double phi = 0;
    std::optional<std::string> classification;
    std::optional<double> pressure;
  };
  std::vector<ScalingResult> scaling_results(std::int64_t history_id);
  std::vector<FitRow> fits(std::int64_t history_id);
  // The history's packings cut off by relax.max_steps that its verdict must name: the points
  // of its fit (the fixed form's, which the free form shares) and its bracket's end probes.
  Unsettled unsettled(std::int64_t history_id);
  void set_fit_assessment(std::int64_t history_id, const std::string& mode, const FitAssessment& a);
  std::optional<std::string> ensemble_fingerprint(std::int64_t stage_id, const std::string& key);
  void upsert_ensemble(const EnsembleRow& e);

 private:
  // The ensemble_members rows of the ensemble, replaced by its members.
  void replace_members(const EnsembleRow& e);
  Db& db_;
};

}  // namespace jamlab::orch
