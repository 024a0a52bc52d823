#pragma once
// The reference contact force loop: one pair at a time, straight from the paper's equations,
// kept as the oracle that the batched kernel (pair_kernel.hpp) is tested against (OpenMM
// style). Order per contact follows LAMMPS GRANULAR: normal force, (no contact damping: the
// paper damps globally), Coulomb limit on the tangential spring, tangential force and torques.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/force_tally.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/periodic_box.hpp"
#include "core/tangential_history.hpp"

namespace jamlab {

// Contact forces of the pairs in rows [begin, end), added into `force` and `torque` (arrays
// of N, torque unused without tangential forces); updates those rows' springs with the
// relative motion over dt [s] (velocities are those at the half step, as in velocity Verlet).
template <class Law>
ForceTally reference_contact_forces(const Particles& p, const PeriodicBox& box,
                                    const NeighbourList& nl, TangentialHistory* history,
                                    const Law& law, double dt, std::size_t begin, std::size_t end,
                                    Vec3* force, Vec3* torque) {
  ForceTally t;
  const std::uint32_t* row = nl.row_start.data();
  const std::uint32_t* nb = nl.neighbour.data();
  double trace = 0, max_xi = 0;
  double worst_xi = 0, worst_r = 1;  // max xi / r tracked without a division per contact
  long contacts = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 xi_pos = p.pos[i];
    const double ri = p.radius[i];
    Vec3 fi{};
    Vec3 ti{};
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) {
      const std::uint32_t j = nb[k];
      const Vec3 d = box.minimum_image(xi_pos - p.pos[j]);
      const double rj = p.radius[j];
      const double touch = ri + rj;
      const double r2 = dot(d, d);
      if (r2 >= touch * touch) {
        if constexpr (Law::kTangential) history->spring[k] = Vec3{};
        continue;
      }
      const double r = std::sqrt(r2);
      const double xi = 0.5 * (touch - r);
      const double inv = 1.0 / (r * touch);  // one division serves 1/r and 1/(R_i + R_j)
      const Vec3 nrm = d * (touch * inv);    // from j to i
      const double r_eff = 2 * ri * rj * (r * inv);
      const double fn = law.normal(xi, r_eff);
      Vec3 f = nrm * fn;
      if constexpr (Law::kTangential) {
        const double ai = ri - xi, aj = rj - xi;  // centre-to-contact-plane distances
        const Vec3 vrel = p.vel[i] - p.vel[j] - cross(p.omega[i] * ai + p.omega[j] * aj, nrm);
        const Vec3 vt = vrel - nrm * dot(nrm, vrel);
        Vec3 s = history->spring[k];
        law.spring_step(s.x, s.y, s.z, nrm.x, nrm.y, nrm.z, vt.x, vt.y, vt.z, r_eff, xi, fn, dt);
        history->spring[k] = s;
        f += s;
        const Vec3 tq = cross(nrm, s);  // torque = -a n x F_t on both grains
        ti -= tq * ai;
        torque[j] -= tq * aj;
      }
      fi += f;
      force[j] -= f;
      trace += dot(d, f);
      ++contacts;
      max_xi = std::max(max_xi, xi);
      const double r_small = std::min(ri, rj);
      if (xi * worst_r > worst_xi * r_small) worst_xi = xi, worst_r = r_small;
    }
    force[i] += fi;
    if constexpr (Law::kTangential) torque[i] += ti;
  }
  t.virial_trace = trace;
  t.contacts = contacts;
  t.max_overlap = max_xi;
  t.max_overlap_ratio = worst_xi / worst_r;
  return t;
}

}  // namespace jamlab
