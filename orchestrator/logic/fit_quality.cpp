#include "logic/fit_quality.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace jamlab::orch {
namespace {

void add(std::vector<std::string>& causes, std::string c) {
  causes.push_back(std::move(c));
}

void errors_exceed_values(const ScalingFit& f, const char* mode, std::vector<std::string>& out) {
  struct P {
    const char* name;
    double v, se;
  };
  for (const P& p :
       {P{"Z_c", f.z_c, f.z_c_se}, P{"alpha", f.alpha, f.alpha_se}, P{"beta", f.beta, f.beta_se}})
    if (!(p.se <= std::fabs(p.v)))
      add(out, fmt::format("{} fit: {} = {:.3g} +- {:.2g}, error exceeds value", mode, p.name, p.v,
                           p.se));
}

}  // namespace

std::string unsettled_causes(const Unsettled& u) {
  std::string out;
  if (u.points > 0)
    out = fmt::format(
        "{} of {} fit points stopped at relax.max_steps unconverged: their pressures had not "
        "settled",
        u.points, u.of);
  if (!u.bracket.empty()) {
    std::string phis;
    for (double phi : u.bracket) phis += (phis.empty() ? "" : ", ") + fmt::format("{:.5f}", phi);
    out += (out.empty() ? "" : "; ") +
           fmt::format(
               "the bracket end{} at phi = {} stopped at relax.max_steps unconverged: "
               "phi_c depends on that cap",
               u.bracket.size() > 1 ? "s" : "", phis);
  }
  return out;
}

FitQuality assess_fits(const std::optional<ScalingFit>& free,
                       const std::optional<ScalingFit>& fixed, double bracket_lo, double bracket_hi,
                       bool on_bound, const Unsettled& unsettled) {
  std::vector<std::string> causes;
  if (unsettled.any()) add(causes, unsettled_causes(unsettled));
  bool have_free = free && free->ok, have_fixed = fixed && fixed->ok;
  if (free && !free->ok) add(causes, "free fit failed: " + free->message);
  if (fixed && !fixed->ok) add(causes, "fixed fit failed: " + fixed->message);
  if (have_free) {
    if (on_bound) add(causes, fmt::format("free fit: phi_c held on its bound {:.5f}", free->phi_c));
    // 1e-9: the bound itself is the bracket's lower end; only a real excursion counts.
    else if (free->phi_c < bracket_lo - 1e-9 || free->phi_c > bracket_hi + 1e-9)
      add(causes, fmt::format("free fit: phi_c = {:.5f} outside the bracket [{:.5f}, {:.5f}]",
                              free->phi_c, bracket_lo, bracket_hi));
    errors_exceed_values(*free, "free", causes);
  }
  if (have_fixed) errors_exceed_values(*fixed, "fixed", causes);
  if (have_free && have_fixed) {
    struct P {
      const char* name;
      double a, sa, b, sb;
    };
    for (const P& p : {P{"Z_c", free->z_c, free->z_c_se, fixed->z_c, fixed->z_c_se},
                       P{"alpha", free->alpha, free->alpha_se, fixed->alpha, fixed->alpha_se},
                       P{"beta", free->beta, free->beta_se, fixed->beta, fixed->beta_se}}) {
      double s = std::hypot(p.sa, p.sb);
      if (std::fabs(p.a - p.b) > kDisagreeSigmas * s)
        add(causes, fmt::format("{}: free {:.3g} and fixed {:.3g} differ by more than {:g} "
                                "combined errors ({:.2g})",
                                p.name, p.a, p.b, kDisagreeSigmas, s));
    }
  }
  FitQuality q;
  q.ill_conditioned = !causes.empty();
  for (std::size_t i = 0; i < causes.size(); ++i) q.causes += (i ? "; " : "") + causes[i];
  return q;
}

}  // namespace jamlab::orch
