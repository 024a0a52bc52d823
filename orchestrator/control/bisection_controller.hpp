#pragma once
#include "control/stage_controller.hpp"
#include "control/trunk_branch.hpp"
#include "logic/bisection.hpp"
#include "store/bisection_store.hpp"
#include "store/probe_store.hpp"

namespace jamlab::orch {

// One bisection per history. The rounds live in bisection_probes; a round is applied (by the
// pure apply_round) once all its jobs have ended. With branching, a round's probes become jobs
// with protocol.start = {kind: checkpoint, path} taken from the history's trunk (the probe at
// hi, which writes compression checkpoints), without changing the bracket logic.

class BisectionController : public StageController {
 public:
  BisectionController(const StudyContext& ctx, const Stage& stage);
  void reconcile(Store& store) override;
  int expected_more_jobs(Store& store) override;

 private:
  // history_spec is the probes' history (probe_history), not the stored one.
  using Row = BisectionRow;
  void start(Store& store, std::int64_t stage_id);
  // Applies the current round if it is complete; true when a round was applied and the
  // bisection still runs (the next round may already be complete: shared jobs).
  bool advance(Store& store, Row& row, std::int64_t stage_id);
  // Failed branched probes of the current round get a job from scratch; true if any did.
  bool replace_failed_branches(Store& store, const Row& row, std::int64_t stage_id,
                               const std::vector<ProbeRow>& probes);
  // With branch_lo, the verify round's lo probe, once the trunk has ended; true if added.
  bool add_deferred_lo(Store& store, const Row& row, std::int64_t stage_id,
                       const std::vector<ProbeRow>& probes);
  // The current round's answers and the earlier rounds'; false while the round still runs.
  bool read_round(Store& store, const Row& row, std::vector<ProbeRow>& probes,
                  std::vector<Probe>& round, std::vector<Probe>& earlier);
  void report_round(Store& store, const Row& row, int applied_round, int new_anomalies);
  void add_round(Store& store, const Row& row, std::int64_t stage_id, int round,
                 const std::vector<double>& phis);
  // Branching (study field "branching", on by default): the trunk is the job at hi that
  // writes checkpoints at kBranchMarks phis in [lo, hi); probe_spec turns a phi into the
  // trunk itself, a job starting from the trunk's checkpoint just below phi, or (no trunk
  // result yet, or its checkpoint file is gone) a job compressing from scratch.
  nlohmann::json trunk_spec(const Row& row) const;
  nlohmann::json probe_spec(Store& store, const Row& row, double phi, nlohmann::json* branch) const;
  std::vector<Row> load(Store& store, std::int64_t stage_id, bool running_only);

  const StudyContext& ctx_;
  const Stage& stage_;
  BisectionParams params_;
};

}  // namespace jamlab::orch
