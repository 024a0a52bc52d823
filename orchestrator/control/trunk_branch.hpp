#pragma once
// Branching from a bisection's trunk (docs/orchestrator.md, Branching). A history's trunk is
// its job at hi, which writes compression checkpoints at kBranchMarks phis in [lo, hi). Any
// later job of the history at phi, a bisection probe or a scaling packing, can start from the
// trunk's checkpoint just below phi and compress only the rest of the way: the compression is
// anchored, so that is bit-identical to compressing from scratch, and the history is
// compressed once.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "store/store.hpp"
#include "study/study.hpp"

namespace jamlab::orch {

// Checkpoints the trunk writes, evenly spaced in [lo, hi); with `below_lo`, one more a step
// under lo, from which the lo probe can branch (BisectionStage::branch_lo).
inline constexpr int kBranchMarks = 32;
std::vector<double> branch_marks(double lo, double hi, bool below_lo = false);

// The trunk of a history whose probes run `probe_history_spec` (probe_history) in bisection
// stage `b` (its bracket, and branch_lo); canonical, so its hash finds the job. The bisection
// and the scaling stage after it both find the trunk through here, so they cannot disagree.
nlohmann::json trunk_spec(const nlohmann::json& probe_history_spec, const BisectionStage& b);

struct TrunkBranch {
  std::optional<nlohmann::json> start;  // protocol.start of the branched job; none: scratch
  nlohmann::json detail;                // what the branch event records, when it branches
  std::optional<std::string> missing;   // the checkpoint file the trunk listed but is gone
  std::int64_t trunk_job = 0;
  // `scratch` (the job at phi) started from the checkpoint, canonical; scratch itself when
  // there is none.
  nlohmann::json applied_to(nlohmann::json scratch) const;
};

// Where a job at phi can start: the trunk's checkpoint with the largest phi below it, once the
// trunk is done and while the file is there.
TrunkBranch branch_from_trunk(Store& store, const nlohmann::json& trunk, double phi);

// Whether a job spec starts from a checkpoint.
bool is_branched(const nlohmann::json& spec);

}  // namespace jamlab::orch
