#pragma once
#include "control/stage_controller.hpp"

namespace jamlab::orch {

// The Cartesian product, all at once: every point is independent.
class GridController : public StageController {
 public:
  GridController(const StudyContext& ctx, const Stage& stage) : ctx_(ctx), stage_(stage) {}
  void reconcile(Store& store) override;

 private:
  const StudyContext& ctx_;
  const Stage& stage_;
};

}  // namespace jamlab::orch
