#pragma once
#include "control/stage_controller.hpp"
#include "logic/bisection.hpp"

namespace jamlab::orch {

// One bisection per history. The rounds live in bisection_probes; a round is applied (by the
// pure apply_round) once all its jobs have ended. Issue 5's branching from checkpoints fits
// here: a round's probes can become jobs with protocol.start = {kind: checkpoint, path} taken
// from a lower jammed-free probe's checkpoints, without changing the bracket logic.
class BisectionController : public StageController {
 public:
  BisectionController(const StudyContext& ctx, const Stage& stage);
  void reconcile(Store& store) override;
  int expected_more_jobs(Store& store) override;

 private:
  struct Row {
    std::int64_t id = 0, history_id = 0;
    BisectionState state;
    nlohmann::json history_spec;
    std::string label;
  };
  void start(Store& store, std::int64_t stage_id);
  // Applies the current round if it is complete; true when a round was applied and the
  // bisection still runs (the next round may already be complete: shared jobs).
  bool advance(Store& store, Row& row, std::int64_t stage_id);
  void add_round(Store& store, const Row& row, std::int64_t stage_id, int round,
                 const std::vector<double>& phis);
  void save(Store& store, const Row& row);
  std::vector<Row> load(Store& store, std::int64_t stage_id, bool running_only);

  const StudyContext& ctx_;
  const Stage& stage_;
  BisectionParams params_;
};

}  // namespace jamlab::orch
