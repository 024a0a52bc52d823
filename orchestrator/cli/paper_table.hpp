#pragma once
// Table I of Zhang & Makse 2005, for `jamlab report` to print beside the measured values.
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace jamlab::orch {

struct PaperRow {
  const char* system;
  bool emulsion;
  double friction;  // +inf for mu = infinity
  double rate;      // m/s; emulsions: 1.5e-2 (and 1e-3, same values)
  double phi_c, z_c, alpha, beta;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline constexpr std::array<PaperRow, 6> kPaperTable = {{
    {"Emulsion, mu=0", true, 0, 1.5e-2, 0.645, 6.01, 1.25, 0.51},
    {"Granular, mu=0.3", false, 0.3, 2e4, 0.604, 4.52, 1.52, 0.46},
    {"Granular, mu=0.3", false, 0.3, 2e3, 0.590, 4.53, 1.46, 0.45},
    {"Granular, mu=0.3", false, 0.3, 2e2, 0.581, 4.53, 1.48, 0.46},
    {"Granular, mu=0.3", false, 0.3, 2e1, 0.576, 4.54, 1.52, 0.47},
    {"Granular, mu=inf", false, kInf, 2e2, 0.571, 3.98, 1.66, 0.45},
}};

// The row for a system: same kind and friction, nearest rate in log; nullptr when none.
inline const PaperRow* paper_row(bool emulsion, double friction, double rate) {
  const PaperRow* best = nullptr;
  double dist = kInf;
  for (const auto& r : kPaperTable) {
    if (r.emulsion != emulsion) continue;
    if (!emulsion && !(r.friction == friction || std::fabs(r.friction - friction) < 1e-9)) continue;
    double d = rate > 0 ? std::fabs(std::log(rate / r.rate)) : 0;
    if (d < dist) dist = d, best = &r;
  }
  return best;
}

}  // namespace jamlab::orch
