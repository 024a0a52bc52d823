#pragma once
// When a scaling fit can be believed. A fit is ill-conditioned when its phi_c sits on the
// bound it was held to or outside the bisection's bracket, when an error exceeds its value,
// when the free and the fixed-phi_c forms disagree beyond their errors, or when it rests on
// packings whose relaxation was cut off by relax.max_steps (result status not_converged): fit
// points whose pressure had not settled, or a bracket end whose classification the cap chose;
// the verdict names every cause, so a reader knows which number not to quote.
#include <optional>
#include <string>
#include <vector>

#include "logic/power_law_fit.hpp"

namespace jamlab::orch {

struct FitQuality {
  bool ill_conditioned = false;
  std::string causes;  // "; "-separated, empty when consistent
};

// Two values disagree when they differ by more than this many combined standard errors.
inline constexpr double kDisagreeSigmas = 2.0;

// The packings of one history that stopped at relax.max_steps before their relaxation met its
// criterion: how many of the fit's points, and the phi of each bracket end that did.
struct Unsettled {
  int points = 0;
  int of = 0;                   // the fit's points
  std::vector<double> bracket;  // phi of the bracket's end probes that are not_converged
  bool any() const { return points > 0 || !bracket.empty(); }
};

// free/fixed: the two fits of one history (either may be absent or failed). bracket: the
// bisection's final [lo, hi]. on_bound: the free fit's phi_c was held at the bracket's lower
// end (fit_scaling_above).
FitQuality assess_fits(const std::optional<ScalingFit>& free,
                       const std::optional<ScalingFit>& fixed, double bracket_lo, double bracket_hi,
                       bool on_bound, const Unsettled& unsettled = {});

// The causes an Unsettled adds to a verdict ("; "-separated, empty when none).
std::string unsettled_causes(const Unsettled& u);

}  // namespace jamlab::orch
