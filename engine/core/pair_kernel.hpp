#pragma once
// The contact force loop, a template on the force law: one instantiation per law, no branch
// or virtual call per pair. Order per contact follows LAMMPS GRANULAR: normal force, (no
// contact damping: the paper damps globally), Coulomb limit on the tangential spring,
// tangential force and torques.
#include <algorithm>
#include <cmath>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/periodic_box.hpp"
#include "core/tangential_history.hpp"

namespace jamlab {

// What one force evaluation measured on the way, at no extra pass.
struct ForceTally {
  double virial[3][3] = {};  // sum over contacts of branch_a * F_b [N m]
  long contacts = 0;
  double max_overlap_ratio = 0;  // max over contacts of xi / min(R_i, R_j)
  double max_overlap = 0;        // max xi [m]
  double potential_energy = 0;   // sum of U(xi) [J]
};

// Contact forces and torques on every particle for the current positions; updates the
// tangential springs with the relative motion over dt [s] (velocities are those at the
// half step, as in velocity Verlet).
template <class Law>
ForceTally compute_contact_forces(Particles& p, const PeriodicBox& box, const NeighbourList& nl,
                                  TangentialHistory* history, const Law& law, double dt) {
  ForceTally t;
  const std::size_t n = p.size();
  std::fill(p.force.begin(), p.force.end(), Vec3{});
  if constexpr (Law::kTangential) std::fill(p.torque.begin(), p.torque.end(), Vec3{});
  const std::uint32_t* row = nl.row_start.data();
  const std::uint32_t* nb = nl.neighbour.data();
  double v00 = 0, v01 = 0, v02 = 0, v10 = 0, v11 = 0, v12 = 0, v20 = 0, v21 = 0, v22 = 0;
  double energy = 0, max_ratio = 0, max_xi = 0;
  long contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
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
      const Vec3 nrm = d * (1.0 / r);  // from j to i
      const double r_eff = 2 * ri * rj / touch;
      const double fn = law.normal(xi, r_eff);
      Vec3 f = nrm * fn;
      if constexpr (Law::kTangential) {
        const double ai = ri - xi, aj = rj - xi;  // centre-to-contact-plane distances
        const Vec3 vrel = p.vel[i] - p.vel[j] - cross(p.omega[i] * ai + p.omega[j] * aj, nrm);
        const Vec3 vt = vrel - nrm * dot(nrm, vrel);
        Vec3 s = history->spring[k];
        // Keep the spring in the current tangent plane without changing its length: a rigid
        // rotation of the pair must not create or destroy tangential force.
        const double s2 = dot(s, s);
        if (s2 > 0) {
          s -= nrm * dot(nrm, s);
          const double p2 = dot(s, s);
          if (p2 > 0) s *= std::sqrt(s2 / p2);
        }
        // Mindlin increment dF_t = -k_t (R xi)^1/2 ds with ds = v_t dt / 2 (2s is the
        // relative displacement), paper Eq. (2).
        s -= vt * (law.kt * std::sqrt(r_eff * xi) * 0.5 * dt);
        if constexpr (Law::kCoulombLimit) {
          const double limit = law.mu * fn;
          const double m2 = dot(s, s);
          if (m2 > limit * limit) s *= limit / std::sqrt(m2);  // slide: reset to Coulomb
        }
        history->spring[k] = s;
        f += s;
        const Vec3 tq = cross(nrm, s);  // torque = -a n x F_t on both grains
        ti -= tq * ai;
        p.torque[j] -= tq * aj;
      }
      fi += f;
      p.force[j] -= f;
      v00 += d.x * f.x, v01 += d.x * f.y, v02 += d.x * f.z;
      v10 += d.y * f.x, v11 += d.y * f.y, v12 += d.y * f.z;
      v20 += d.z * f.x, v21 += d.z * f.y, v22 += d.z * f.z;
      energy += law.energy(xi, r_eff);
      ++contacts;
      max_xi = std::max(max_xi, xi);
      max_ratio = std::max(max_ratio, xi / std::min(ri, rj));
    }
    p.force[i] += fi;
    if constexpr (Law::kTangential) p.torque[i] += ti;
  }
  t.virial[0][0] = v00, t.virial[0][1] = v01, t.virial[0][2] = v02;
  t.virial[1][0] = v10, t.virial[1][1] = v11, t.virial[1][2] = v12;
  t.virial[2][0] = v20, t.virial[2][1] = v21, t.virial[2][2] = v22;
  t.contacts = contacts;
  t.potential_energy = energy;
  t.max_overlap = max_xi;
  t.max_overlap_ratio = max_ratio;
  return t;
}

}  // namespace jamlab
