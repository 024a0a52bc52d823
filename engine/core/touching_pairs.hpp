#pragma once
// Visits every touching pair of the neighbour list (read-only): the one loop that the
// snapshot, the energy, the contact count and the stiffness bound all share.
#include <cmath>
#include <cstdint>

#include "core/system.hpp"

namespace jamlab {

struct TouchingPair {
  std::size_t i;
  std::uint32_t j;
  std::uint32_t entry;  // index into the neighbour list (and the tangential history)
  Vec3 branch;          // x_i - x_j, minimum image [m]
  double distance;      // |branch| [m]
  double overlap;       // xi = (R_i + R_j - distance) / 2 [m]
  double r_eff;         // 2 R_i R_j / (R_i + R_j) [m]
};

template <class Visit>
void for_each_touching_pair(const System& sys, Visit visit) {
  const Particles& p = sys.particles;
  if (sys.list.row_start.empty()) return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = sys.list.row_start[i]; k < sys.list.row_start[i + 1]; ++k) {
      const std::uint32_t j = sys.list.neighbour[k];
      const Vec3 d = sys.box.minimum_image(p.pos[i] - p.pos[j]);
      const double touch = p.radius[i] + p.radius[j];
      const double r2 = dot(d, d);
      if (r2 >= touch * touch) continue;
      const double r = std::sqrt(r2);
      visit(TouchingPair{i, j, k, d, r, 0.5 * (touch - r), 2 * p.radius[i] * p.radius[j] / touch});
    }
  }
}

}  // namespace jamlab
