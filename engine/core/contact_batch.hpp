#pragma once
// A batch of touching pairs laid out as arrays, so that the force arithmetic of a contact
// runs in one SIMD lane (pair_kernel.hpp). Units are those of the particles: [m], [m/s], [N].
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/force_tally.hpp"
#include "core/particles.hpp"
#include "core/thread_buffers.hpp"
#include "core/vec3.hpp"

namespace jamlab {

// |d|^2 [m^2] with its fmas written out: the gather tests touching with it and the arithmetic
// takes it again from the stored separation, and left to contraction the scalar gather and the
// vector loop need not round it alike. Taking it again costs less than storing it.
inline double squared_norm(double x, double y, double z) {
  return std::fma(z, z, std::fma(x, x, y * y));
}

template <class Law>
class ContactBatch {
 public:
  // Lanes of the widest vector (8 doubles, AVX-512); every width below divides it. Padding
  // gives every lane valid input; it does not make the compiler's main loop and remainder
  // round alike, which is the arithmetic's own job (the fma below).
  static constexpr int kLanes = 8;
  static constexpr int kCapacity = 256;  // contacts; 256 x ~17 arrays stay in L1/L2

  // Stores pair (i, j), list entry k and separation d = x_i - x_j [m] in slot n, whether or
  // not the pair touches: the caller advances n only if it does.
  void put(int n, std::uint32_t i, std::uint32_t j, std::uint32_t k, const Vec3& d, double ri,
           double rj) {
    pi_[n] = i, pj_[n] = j, pk_[n] = k;
    dx_[n] = d.x, dy_[n] = d.y, dz_[n] = d.z, ri_[n] = ri, rj_[n] = rj;
  }

  // Forces (and, with tangential forces, updated springs and torques) of contacts [0, n),
  // 0 < n <= kCapacity; `spring` is the history aligned with the list, read here, written by
  // scatter(). The arithmetic is reference_contact_forces()'s, contact for contact.
  // kGhosts: partners marked kGhost are the sink's ghost slots (thread_buffers.hpp).
  template <bool kGhosts = false>
  [[gnu::noinline]] void evaluate(int n, const Law& law, const Particles& p, const Vec3* spring,
                                  double dt, ForceTally& tally,
                                  const SpillSink& sink = SpillSink{}) {
    const int padded = pad(n);
    double trace = 0, max_xi = 0, max_ratio = 0;
    const Vec3* vel = p.vel.data();
    const Vec3* omega = p.omega.data();
    // A partner's velocity and spin are read from one of two arrays. Chosen as pointers, per
    // lane, the select kept gcc from vectorising the loop; chosen as addresses, it does not.
    const std::uintptr_t vel_at = reinterpret_cast<std::uintptr_t>(vel);
    const std::uintptr_t omega_at = reinterpret_cast<std::uintptr_t>(omega);
    const std::uintptr_t ghost_vel_at = reinterpret_cast<std::uintptr_t>(sink.ghost_vel);
    const std::uintptr_t ghost_omega_at = reinterpret_cast<std::uintptr_t>(sink.ghost_omega);
#pragma omp simd reduction(+ : trace) reduction(max : max_xi, max_ratio)
    for (int m = 0; m < padded; ++m) {
      const double ri = ri_[m], rj = rj_[m];
      const double touch = ri + rj;
      const double r = std::sqrt(squared_norm(dx_[m], dy_[m], dz_[m]));
      const double xi = 0.5 * (touch - r);   // half the overlap, paper Sec. II [m]
      const double inv = 1.0 / (r * touch);  // one division serves 1/r and 1/(R_i + R_j)
      const double scale = touch * inv;      // 1 / r
      const double nx = dx_[m] * scale, ny = dy_[m] * scale, nz = dz_[m] * scale;  // j to i
      const double r_eff = 2 * ri * rj * (r * inv);
      const double fn = law.normal(xi, r_eff);
      double fx = nx * fn, fy = ny * fn, fz = nz * fn;
      if constexpr (Law::kTangential) {
        const std::uint32_t i = pi_[m], j = pj_[m];
        const Vec3* vj = &vel[j];
        const Vec3* wj = &omega[j];
        if constexpr (kGhosts) {
          const bool ghost = is_ghost(j);
          const std::uintptr_t offset = unmarked(j) * sizeof(Vec3);
          vj = reinterpret_cast<const Vec3*>((ghost ? ghost_vel_at : vel_at) + offset);
          wj = reinterpret_cast<const Vec3*>((ghost ? ghost_omega_at : omega_at) + offset);
        }
        const double ai = ri - xi, aj = rj - xi;  // centre-to-contact-plane distances [m]
        const double wx = omega[i].x * ai + wj->x * aj;
        const double wy = omega[i].y * ai + wj->y * aj;
        const double wz = omega[i].z * ai + wj->z * aj;
        // v_rel = v_i - v_j - (w x n), then its tangential part.
        const double vx = vel[i].x - vj->x - (wy * nz - wz * ny);
        const double vy = vel[i].y - vj->y - (wz * nx - wx * nz);
        const double vz = vel[i].z - vj->z - (wx * ny - wy * nx);
        const double vn = nx * vx + ny * vy + nz * vz;
        const double tx = vx - nx * vn, ty = vy - ny * vn, tz = vz - nz * vn;
        const Vec3 s0 = spring[pk_[m]];
        double sx = s0.x, sy = s0.y, sz = s0.z;
        law.spring_step(sx, sy, sz, nx, ny, nz, tx, ty, tz, r_eff, xi, fn, dt);
        sx_[m] = sx, sy_[m] = sy, sz_[m] = sz;
        // An explicit fma: left to contraction, the compiler's 16-lane main loop rounded
        // n fn + s in two steps and its 8-lane remainder in one, so a contact's force depended
        // on its slot in the batch (tests/engine/contact_batch_test.cpp).
        fx = std::fma(nx, fn, sx), fy = std::fma(ny, fn, sy), fz = std::fma(nz, fn, sz);
        // n x F_t: the torque on either grain is minus its lever arm times this.
        qx_[m] = ny * sz - nz * sy, qy_[m] = nz * sx - nx * sz, qz_[m] = nx * sy - ny * sx;
        ai_[m] = ai, aj_[m] = aj;
      }
      fx_[m] = fx, fy_[m] = fy, fz_[m] = fz;
      const double live = m < n ? 1.0 : 0.0;  // padding lanes count for nothing
      trace += live * (dx_[m] * fx + dy_[m] * fy + dz_[m] * fz);
      max_xi = std::max(max_xi, live * xi);
      max_ratio = std::max(max_ratio, live * xi / std::min(ri, rj));
    }
    tally.add({.virial_trace = trace,
               .contacts = n,
               .max_overlap_ratio = max_ratio,
               .max_overlap = max_xi});
  }

  // Adds the reactions of contacts [0, n) to both grains, in list order, and stores springs.
  // Particles from sink->own_end on belong to a later thread: their reactions are summed into
  // their spill slots (thread_buffers.hpp).
  // With ghosts a partner's mark gives its spill slot directly.
  template <bool kGhosts = false>
  [[gnu::noinline]] void scatter(int n, Vec3* force, Vec3* torque, Vec3* spring,
                                 const SpillSink& sink) const {
    for (int m = 0; m < n; ++m) {
      const Vec3 f{fx_[m], fy_[m], fz_[m]};
      const std::uint32_t j = pj_[m];
      force[pi_[m]] += f;
      const bool own = kGhosts ? !is_ghost(j) : j < sink.own_end;
      const std::uint32_t at = kGhosts ? unmarked(j) : j;
      Vec3* fj = own ? &force[at] : &sink.force[kGhosts ? at : sink.slot[j - sink.own_end]];
      *fj -= f;
      if constexpr (Law::kTangential) {
        const Vec3 q{qx_[m], qy_[m], qz_[m]};
        torque[pi_[m]] -= q * ai_[m];
        spring[pk_[m]] = Vec3{sx_[m], sy_[m], sz_[m]};
        Vec3* tj = own ? &torque[at] : &sink.torque[kGhosts ? at : sink.slot[j - sink.own_end]];
        *tj -= q * aj_[m];
      }
    }
  }

 private:
  // Fills the lanes after the last contact with copies of it, so that every lane computes
  // something finite from valid indices; returns n rounded up to whole vectors.
  int pad(int n) {
    const int padded = (n + kLanes - 1) / kLanes * kLanes;
    for (int m = n; m < padded; ++m) {
      pi_[m] = pi_[n - 1], pj_[m] = pj_[n - 1], pk_[m] = pk_[n - 1];
      dx_[m] = dx_[n - 1], dy_[m] = dy_[n - 1], dz_[m] = dz_[n - 1];
      ri_[m] = ri_[n - 1], rj_[m] = rj_[n - 1];
    }
    return padded;
  }

  alignas(64) double dx_[kCapacity], dy_[kCapacity], dz_[kCapacity];
  alignas(64) double ri_[kCapacity], rj_[kCapacity];
  alignas(64) double fx_[kCapacity], fy_[kCapacity], fz_[kCapacity];
  // Tangential forces only.
  alignas(64) double sx_[kCapacity], sy_[kCapacity], sz_[kCapacity];
  alignas(64) double qx_[kCapacity], qy_[kCapacity], qz_[kCapacity];
  alignas(64) double ai_[kCapacity], aj_[kCapacity];
  std::uint32_t pi_[kCapacity], pj_[kCapacity], pk_[kCapacity];
};

}  // namespace jamlab
