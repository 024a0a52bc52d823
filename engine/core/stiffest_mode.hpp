#pragma once
// An upper estimate of the highest vibration frequency of the contact network, from which the
// time step's stability follows: velocity Verlet is stable while omega_max dt < 2.
//
// Gershgorin's theorem bounds the largest eigenvalue of M^-1 K by the largest row sum,
// lambda_max <= max_i sum_j 2 k_ij / m_i, with k_ij the contact stiffness dF/d(2 xi). For
// frictional contacts the tangential spring acts on translation and rotation together,
// (1/m + a^2/I) = 3.5/m per grain for I = (2/5) m R^2, so it counts as 3.5 k_t. An isolated
// pair gives exactly its own frequency; a packing of coordination z about sqrt(z) times that.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/system.hpp"
#include "core/touching_pairs.hpp"

namespace jamlab {

template <class Law>
double stiffest_mode_omega(const System& sys, const Law& law) {
  const Particles& p = sys.particles;
  std::vector<double> row(p.size(), 0.0);
  for_each_touching_pair(sys, [&](const TouchingPair& t) {
    double k_c = law.stiffness(t.overlap, t.r_eff);
    if constexpr (Law::kTangential)
      k_c = std::max(k_c, 3.5 * law.tangential_stiffness(t.overlap, t.r_eff));
    row[t.i] += 2 * k_c;
    row[t.j] += 2 * k_c;
  });
  double lambda = 0;
  for (std::size_t i = 0; i < p.size(); ++i) lambda = std::max(lambda, row[i] * p.inv_mass[i]);
  return std::sqrt(lambda);
}

}  // namespace jamlab
