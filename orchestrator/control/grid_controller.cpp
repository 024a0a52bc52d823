#include "control/grid_controller.hpp"

#include "store/stage_jobs.hpp"
#include "study/job_builder.hpp"

namespace jamlab::orch {

void GridController::reconcile(Store& store) {
  std::int64_t stage_id = ctx_.stage_ids.at(stage_.name);
  std::string status = store.stage_status(stage_id);
  if (status == "pending") {
    for (const auto& combo : stage_.combinations)
      for (int r = 0; r < stage_.grid.replicas; ++r) {
        HistorySpec h = make_history(*ctx_.study, combo, r);
        auto job = h.phi ? job_at_phi(h.spec, *h.phi) : h.spec;
        store.ensure_job(job, kPriorityGrid, stage_id, std::nullopt, "grid");
      }
    store.set_stage_status(stage_id, "active");
    status = "active";
  }
  if (status != "active") return;
  if (store.stage_jobs().open(stage_id) == 0) store.set_stage_status(stage_id, "done");
}

}  // namespace jamlab::orch
