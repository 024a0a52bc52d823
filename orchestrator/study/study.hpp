#pragma once
// A study as validated from studies/*.json: what to run, not how far it got (that is in the
// database).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "store/study_records.hpp"
#include "study/slurm_settings.hpp"

namespace jamlab::orch {

// Which results count as jammed in a bisection: the worker's classification by default, or
// the relaxed contact pressure against a threshold [Pa].
struct JammedCriterion {
  std::optional<double> pressure_above;
  bool is_jammed(const std::optional<std::string>& classification,
                 const std::optional<double>& pressure) const {
    if (pressure_above) return pressure && *pressure > *pressure_above;
    return classification && *classification == "jammed";
  }
};

struct GridStage {
  int replicas = 1;
};

struct BisectionStage {
  double lo = 0, hi = 0, tolerance = 0;
  int max_probes = 20;
  int probes_per_round = 1;
  bool verify_bracket = true;  // probe lo and hi first instead of trusting them
  // Run each history's compression once: a trunk job compresses to hi writing checkpoints
  // (kBranchMarks of them, evenly spaced in [lo, hi)), and later probes start from the
  // checkpoint just below their phi (docs/orchestrator.md, Branching).
  bool branching = true;
  // The verify round's lo probe waits for the trunk and starts from its checkpoint below lo
  // (a 33rd mark, (hi - lo) / 32 under lo), so that the history is compressed once, not twice.
  // Off by default: the extra mark changes the trunk's spec, and so its job hash.
  bool branch_lo = false;
  // Probes stop relaxing once their answer is certain (protocol.relax.stop_when_certain).
  bool stop_when_certain = false;
  // With stop_when_certain: protocol.relax.certain_horizon of the probes (0: not set), which
  // also stops, as unjammed, a falling pressure projected to the floor within that many windows.
  int certain_horizon = 0;
  JammedCriterion jammed;
};

struct ScalingStage {
  std::string bisection;     // the stage whose phi_c each history starts from
  std::vector<double> dphi;  // phi = phi_c + dphi
  int min_points = 4;
};

struct Stage {
  std::string name;
  std::string kind;  // grid | bisection | scaling
  int index = 0;
  // Each entry is one combination of job-field overrides {"protocol.rate": 0.01, ...}:
  // the product of `cases` and `axes`.
  std::vector<nlohmann::json> combinations;
  GridStage grid;
  BisectionStage bisection;
  ScalingStage scaling;
  nlohmann::json spec;  // the stage's JSON as written

  StageRecord record() const { return {index, name, kind, spec}; }
};

struct Execution {
  int threads_per_worker = 1;
  int max_attempts = 3;      // attempts that crash, time out or write a corrupt result
  double timeout_s = 86400;  // per attempt
  double hang_s = 600;       // no heartbeat progress for this long: hung (0: never)
  SlurmSettings slurm;       // used by --executor slurm only
};

struct Study {
  std::string name;
  std::int64_t seed = 0;
  nlohmann::json base;  // {"scene": ..., "protocol": ..., "measure": ...}
  Execution execution;
  std::vector<Stage> stages;
  nlohmann::json spec;       // the whole study as written
  std::string content_hash;  // canonical hash of spec

  StudyRecord record() const { return {name, content_hash, spec, seed}; }

  const Stage* stage(const std::string& name) const {
    for (const auto& s : stages)
      if (s.name == name) return &s;
    return nullptr;
  }
};

}  // namespace jamlab::orch
