#pragma once
// Contact force laws as small value types (HOOMD-style): the pair kernel is a template on the
// law, so the choice costs nothing per pair. Conventions of Zhang & Makse (2005), Sec. II:
//   xi = (R1 + R2 - r) / 2  (half the overlap) [m],  R = 2 R1 R2 / (R1 + R2) [m].
// Every law gives the normal force magnitude [N], the pair energy U(xi) with dU/dr = -F
// (U = integral of F d(2 xi)) [J], and the contact stiffness dF/d(2 xi) [N/m] used to judge
// the time step.
#include <cmath>

#include "core/fast_pow.hpp"

namespace jamlab {

// Hertz normal force, paper Eq. (1): F_n = (2/3) k_n R^1/2 xi^3/2, k_n = 4G / (1 - nu) [Pa].
struct HertzNormal {
  double kn = 0;

  double normal(double xi, double r_eff) const {
    return (2.0 / 3.0) * kn * std::sqrt(r_eff * xi) * xi;
  }
  double energy(double xi, double r_eff) const {
    return (8.0 / 15.0) * kn * std::sqrt(r_eff * xi) * xi * xi;
  }
  double stiffness(double xi, double r_eff) const { return 0.5 * kn * std::sqrt(r_eff * xi); }
};

// Frictionless grains (mu = 0): Hertz only, no tangential history, no rotation.
struct HertzFrictionless : HertzNormal {
  static constexpr bool kTangential = false;
  static constexpr const char* kName = "hertz (frictionless)";
};

// Hertz-Mindlin with incremental tangential force, paper Eq. (2):
//   dF_t = k_t (R xi)^1/2 ds,  k_t = 8G / (2 - nu) [Pa],  2s = relative tangential displacement,
// truncated at the Coulomb limit |F_t| <= mu F_n, Eq. (4), when kCoulomb.
template <bool kCoulomb>
struct HertzMindlin : HertzNormal {
  static constexpr bool kTangential = true;
  static constexpr bool kCoulombLimit = kCoulomb;
  static constexpr const char* kName = kCoulomb ? "hertz_mindlin" : "hertz_mindlin (mu=inf)";
  double kt = 0;
  double mu = 0;  // unused when !kCoulomb

  // Tangential stiffness per unit tangential displacement 2s (dF_t / d(2s)) [N/m].
  double tangential_stiffness(double xi, double r_eff) const {
    return 0.5 * kt * std::sqrt(r_eff * xi);
  }

  // One step of a contact's spring, the tangential force s = (sx, sy, sz) [N], in the order
  // of LAMMPS GRANULAR's tangential sub-model: carried into the tangent plane of the unit
  // normal n (j to i) without changing its length, so that a rigid rotation of the pair
  // neither creates nor destroys tangential force; incremented by Mindlin's
  // dF_t = -k_t (R xi)^1/2 ds with ds = t dt / 2 for the tangential relative velocity t [m/s]
  // over dt [s], Eq. (2); cut to the Coulomb limit mu fn, Eq. (4). On components, not Vec3,
  // so that the SIMD batch (contact_batch.hpp) runs it in one lane and the reference loop
  // (pair_kernel_reference.hpp) runs the same arithmetic.
  [[gnu::always_inline]] inline void spring_step(double& sx, double& sy, double& sz, double nx,
                                                 double ny, double nz, double tx, double ty,
                                                 double tz, double r_eff, double xi, double fn,
                                                 double dt) const {
    // The length is restored by sqrt(1 + e), e = sn^2 / p2, whose series to e^2 is exact to
    // rounding for e < 1e-5 (the contact turns by a small angle per step).
    const double sn = nx * sx + ny * sy + nz * sz;
    sx = sx - nx * sn, sy = sy - ny * sn, sz = sz - nz * sn;
    const double p2 = sx * sx + sy * sy + sz * sz;
    const double e = p2 > 0 ? sn * sn / p2 : 0.0;
    const double keep = e < 1e-5 ? 1 + e * (0.5 - 0.125 * e) : std::sqrt(1 + e);
    const double kdt = kt * std::sqrt(r_eff * xi) * 0.5 * dt;
    sx = sx * keep - tx * kdt, sy = sy * keep - ty * kdt, sz = sz * keep - tz * kdt;
    if constexpr (kCoulomb) {  // slide: reset to the Coulomb limit
      const double limit = mu * fn;
      const double m2 = sx * sx + sy * sy + sz * sz;
      const double slide = m2 > limit * limit ? limit / std::sqrt(m2) : 1.0;
      sx *= slide, sy *= slide, sz *= slide;
    }
  }
};

// Emulsion droplets, paper Eq. (8): f = 1.23 sigma R^0.28 xi^1.28, a fit of contact areas
// measured in square micrometres. Taken dimensionally as f = 1.23 sigma l0 (R/l0)^0.28
// (xi/l0)^1.28 with l0 = 1 micrometre; for 1-micrometre droplets this is the homogeneous
// form 1.23 sigma xi (xi/R)^0.28.
struct EmulsionNonlinear {
  static constexpr bool kTangential = false;
  static constexpr const char* kName = "emulsion_nonlinear";
  static constexpr double kL0 = 1e-6;  // [m]
  double sigma = 0;                    // interfacial tension [N/m]

  // (R/l0)^0.28 (xi/l0)^1.28 = (xi/l0) (R xi / l0^2)^0.28: one power per contact, not two,
  // and one that vectorises (fast_pow.hpp).
  double normal(double xi, double r_eff) const {
    return 1.23 * sigma * xi * pow_positive(r_eff * xi * (1 / (kL0 * kL0)), 0.28);
  }
  double energy(double xi, double r_eff) const { return 2.0 * normal(xi, r_eff) * xi / 2.28; }
  double stiffness(double xi, double r_eff) const { return 0.5 * 1.28 * normal(xi, r_eff) / xi; }
};

// Linear (Princen) droplets: f = 4 pi sigma xi, as the paper states.
struct EmulsionLinear {
  static constexpr bool kTangential = false;
  static constexpr const char* kName = "emulsion_linear";
  double k = 0;  // 4 pi sigma [N/m]

  double normal(double xi, double) const { return k * xi; }
  double energy(double xi, double) const { return k * xi * xi; }
  double stiffness(double, double) const { return 0.5 * k; }
};

}  // namespace jamlab
