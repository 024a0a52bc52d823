#pragma once
// The contact force loop, a template on the force law: one instantiation per law, no branch
// or virtual call per pair. Order per contact follows LAMMPS GRANULAR: normal force, (no
// contact damping: the paper damps globally), Coulomb limit on the tangential spring,
// tangential force and torques.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/periodic_box.hpp"
#include "core/tangential_history.hpp"
#include "core/thread_buffers.hpp"

namespace jamlab {

// What one force evaluation measured on the way, at no extra pass. Only what the run needs
// every step: the virial trace gives the pressure for the relaxation monitor; the full stress
// tensor and the elastic energy are read-only computes of the state (snapshot.hpp).
struct ForceTally {
  double virial_trace = 0;  // sum over contacts of branch . F [N m]
  long contacts = 0;
  double max_overlap_ratio = 0;  // max over contacts of xi / min(R_i, R_j)
  double max_overlap = 0;        // max xi [m]
};

// Contact forces of the pairs in rows [begin, end), added into `force` and `torque` (arrays
// of N, torque unused without tangential forces); updates those rows' springs with the
// relative motion over dt [s] (velocities are those at the half step, as in velocity Verlet).
template <class Law>
ForceTally accumulate_contact_forces(const Particles& p, const PeriodicBox& box,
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
        // Keep the spring in the current tangent plane without changing its length: a rigid
        // rotation of the pair must not create or destroy tangential force.
        const double sn = dot(nrm, s);
        if (sn != 0) {
          s -= nrm * sn;
          const double p2 = dot(s, s);
          // Length restored by sqrt(1 + e), e = sn^2 / p2, which is tiny (the contact turns by
          // a small angle per step): the series to e^2 is exact to rounding for e < 1e-5.
          if (p2 > 0) {
            const double e = sn * sn / p2;
            s *= e < 1e-5 ? 1 + e * (0.5 - 0.125 * e) : std::sqrt(1 + e);
          }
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

// Contact forces and torques on every particle for the current positions (see
// accumulate_contact_forces). With several threads each takes a contiguous block of rows
// holding about the same number of pairs and scatters into a buffer of its own; buffers are
// summed in thread order, so a given thread count always gives the same bits.
template <class Law>
ForceTally compute_contact_forces(Particles& p, const PeriodicBox& box, const NeighbourList& nl,
                                  TangentialHistory* history, const Law& law, double dt,
                                  ThreadBuffers* buffers = nullptr) {
  const std::size_t n = p.size();
  const int threads = buffers ? buffers->threads() : 1;
  if (threads <= 1) {
    std::fill(p.force.begin(), p.force.end(), Vec3{});
    if constexpr (Law::kTangential) std::fill(p.torque.begin(), p.torque.end(), Vec3{});
    return accumulate_contact_forces(p, box, nl, history, law, dt, 0, n, p.force.data(),
                                     Law::kTangential ? p.torque.data() : nullptr);
  }
  buffers->prepare(nl, n, Law::kTangential);
  std::vector<ForceTally> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    partial[t] = accumulate_contact_forces(p, box, nl, history, law, dt, buffers->begin(t),
                                           buffers->end(t), buffers->force(t), buffers->torque(t));
#pragma omp barrier
    buffers->reduce_into(p, Law::kTangential);
  }
  ForceTally total;
  for (const ForceTally& pt : partial) {
    total.virial_trace += pt.virial_trace;
    total.contacts += pt.contacts;
    total.max_overlap = std::max(total.max_overlap, pt.max_overlap);
    total.max_overlap_ratio = std::max(total.max_overlap_ratio, pt.max_overlap_ratio);
  }
  return total;
}

}  // namespace jamlab
