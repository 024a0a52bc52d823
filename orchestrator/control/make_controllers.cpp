#include "control/bisection_controller.hpp"
#include "control/ensemble_analysis.hpp"
#include "control/grid_controller.hpp"
#include "control/scaling_controller.hpp"

namespace jamlab::orch {

std::vector<std::unique_ptr<StageController>> make_controllers(const StudyContext& ctx) {
  std::vector<std::unique_ptr<StageController>> out;
  // Bisections before scalings, whatever order the study lists them in: a scaling stage
  // reconciled after its bisection sees that round's phi_c in the same pass.
  for (const char* kind : {"grid", "bisection", "scaling"})
    for (const auto& s : ctx.study->stages) {
      if (s.kind != kind) continue;
      if (s.kind == "grid") out.push_back(std::make_unique<GridController>(ctx, s));
      if (s.kind == "bisection") out.push_back(std::make_unique<BisectionController>(ctx, s));
      if (s.kind == "scaling") out.push_back(std::make_unique<ScalingController>(ctx, s));
    }
  // Last: it reads what the stages above wrote in this pass.
  out.push_back(std::make_unique<EnsembleAnalysis>(ctx));
  return out;
}

}  // namespace jamlab::orch
