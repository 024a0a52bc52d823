#pragma once
// The database side of a scaling stage: the bisected histories it scales from, the packings
// of each above its phi_c, and the fits made of them (table fits).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"
#include "logic/power_law_fit.hpp"

namespace jamlab::orch {

struct BisectedHistory {
  std::int64_t id = 0;
  std::string label;
  nlohmann::json spec;
  std::string status;  // the bisection's
  std::optional<double> phi_c;
  double lo = 0, hi = 0;  // the final bracket: highest unjammed and lowest jammed probe
};

// A finished packing of a history, before the stage's criterion says whether it jammed.
struct HistoryPacking {
  std::int64_t job = 0;
  std::optional<double> phi, pressure, z;
  std::optional<std::string> classification;
};

class ScalingStore {
 public:
  explicit ScalingStore(Db& db) : db_(db) {}
  // The histories of the bisection stage with their bisection's outcome, by id.
  std::vector<BisectedHistory> histories(std::int64_t bisection_stage_id);
  // Every relaxed packing of the history above phi, by phi then job: scaling packings and
  // bisection probes alike. Probes stopped once their answer was certain
  // (stop_when_certain) were not relaxed in full: their pressure is an answer's by-product,
  // not a measurement, so they stay out.
  std::vector<HistoryPacking> packings_above(std::int64_t history_id, double phi);
  bool has_fit(std::int64_t stage_id, std::int64_t history_id);
  // Writes (or overwrites) the history's fit in one mode (free, fixed); its values are kept
  // only when status is ok. `points` are the packings it was made of.
  void save_fit(std::int64_t stage_id, std::int64_t history_id, const std::string& mode,
                const std::string& status, const ScalingFit& f, int n_points,
                const nlohmann::json& points);

 private:
  Db& db_;
};

}  // namespace jamlab::orch
