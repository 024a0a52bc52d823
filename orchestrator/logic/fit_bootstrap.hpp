#pragma once
// Confidence intervals for the scaling fit by resampling, because the fit's own standard
// errors assume independent Gaussian residuals, which packings of one compression are not.
// Resampling is two-level: seeds with replacement, then packings within each chosen seed.
#include <cstdint>
#include <functional>
#include <vector>

#include "logic/power_law_fit.hpp"

namespace jamlab::orch {

struct Interval {
  double lo = 0, hi = 0;  // the 15.87 % and 84.13 % percentiles: a 68 % interval
};

struct BootstrapFit {
  int replicates = 0;  // fits that succeeded
  int failed = 0;      // resamples with too few distinct packings, or a failed fit
  Interval phi_c, z_c, alpha, beta;
};

using ScalingFitter = std::function<ScalingFit(const std::vector<ScalingPoint>&)>;

// groups: the packings of each seed (one group: resampling over packings only). Each
// replicate is concatenated and passed to `fit`; `seed` makes the draw reproducible.
BootstrapFit bootstrap_fit(const std::vector<std::vector<ScalingPoint>>& groups,
                           const ScalingFitter& fit, int replicates, std::uint64_t seed);

}  // namespace jamlab::orch
