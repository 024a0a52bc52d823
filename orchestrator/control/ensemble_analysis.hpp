#pragma once
// Derived estimates, refreshed after every reconcile: each history's fit gets a bootstrap
// interval and a quality verdict, and each ensemble (histories of one bisection stage that
// differ only in scene.seed) gets phi_c over its seeds, the jamming window over all its
// probes, and a pooled scaling fit. It reads finished work and writes only derived rows, so
// it can run at any time and twice gives the same answer.
#include "control/stage_controller.hpp"

namespace jamlab::orch {

// Resamples per interval: the 16th and 84th percentiles settle to about 0.1 sd at 200.
inline constexpr int kBootstrapReplicates = 200;

class EnsembleAnalysis : public StageController {
 public:
  explicit EnsembleAnalysis(const StudyContext& ctx) : ctx_(ctx) {}
  void reconcile(Store& store) override;

 private:
  StudyContext ctx_;
};

// The history spec without its seed, canonical: histories with the same key are one ensemble.
std::string ensemble_key(const nlohmann::json& history_spec);
// The label without its "seed=..." word.
std::string ensemble_label(const std::string& history_label);

}  // namespace jamlab::orch
