#pragma once
// When a scaling fit can be believed. A fit is ill-conditioned when its phi_c sits on the
// bound it was held to or outside the bisection's bracket, when an error exceeds its value,
// or when the free and the fixed-phi_c forms disagree beyond their errors; the verdict names
// every cause, so a reader knows which number not to quote.
#include <optional>
#include <string>

#include "logic/power_law_fit.hpp"

namespace jamlab::orch {

struct FitQuality {
  bool ill_conditioned = false;
  std::string causes;  // "; "-separated, empty when consistent
};

// Two values disagree when they differ by more than this many combined standard errors.
inline constexpr double kDisagreeSigmas = 2.0;

// free/fixed: the two fits of one history (either may be absent or failed). bracket: the
// bisection's final [lo, hi]. on_bound: the free fit's phi_c was held at the bracket's lower
// end (fit_scaling_above).
FitQuality assess_fits(const std::optional<ScalingFit>& free,
                       const std::optional<ScalingFit>& fixed, double bracket_lo, double bracket_hi,
                       bool on_bound);

}  // namespace jamlab::orch
