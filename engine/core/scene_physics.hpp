#pragma once
// Time and pressure scales of a scene, from which the time step, the default damping and the
// "counts as zero" floors of the relaxation follow.
#include "core/force_laws.hpp"
#include "core/job.hpp"

namespace jamlab {

// Smallest radius the scene can hold [m] (lognormal: 3 widths below the mean).
double smallest_radius(const SceneSpec& s);

// Reference time t_ref [s] (paper Sec. III.A): for grains the time a shear wave takes to
// cross one grain, 2 R sqrt(rho / G); for droplets the contact period sqrt(m / k) with
// k = df/dxi: 4 pi sigma for the linear law, its value at xi = 0.1 R for the nonlinear one.
double reference_time(const SceneSpec& s);
double time_step(const SceneSpec& s, const ProtocolSpec& p);  // [s]

// Default global damping b [1/s]: 0.02 / t_ref (droplets: t_ref of the linear law). Light on
// purpose: near jamming the slow modes are overdamped, relaxing at omega^2 / b, so heavier damping
// slows relaxation (an unjammed droplet packing at phi = 0.55, N = 300, reaches zero pressure
// in 1.6e4 steps at 0.02 / t_ref and is still at 0.02 Pa after 3e4 steps at 0.2 / t_ref).
double default_damping(const SceneSpec& s);

// Pressure [Pa] that counts as zero: the normal force at xi = 1e-6 R spread over a
// particle's cross-section (2R)^2. Kinetic floor [J per particle]: that force times that xi.
double default_pressure_floor(const SceneSpec& s);
double default_kinetic_floor(const SceneSpec& s);

// Normal force [N] and stiffness dF/d(2 xi) [N/m] at overlap xi for equal spheres of radius r.
double normal_force(const SceneSpec& s, double xi, double r);
double pair_stiffness(const SceneSpec& s, double xi, double r);

// omega dt of the stiffest contact at overlap ratio xi/R, for the smallest particle: velocity
// Verlet is stable for a linear contact while this stays below 2.
double omega_dt(const SceneSpec& s, double dt, double overlap_ratio);

HertzNormal make_hertz_normal(const SceneSpec& s);
EmulsionNonlinear make_emulsion_nonlinear(const SceneSpec& s);
EmulsionLinear make_emulsion_linear(const SceneSpec& s);
template <bool kCoulomb>
HertzMindlin<kCoulomb> make_hertz_mindlin(const SceneSpec& s) {
  HertzMindlin<kCoulomb> law;
  law.kn = make_hertz_normal(s).kn;
  law.kt = 8 * s.shear_modulus / (2 - s.poisson_ratio);
  law.mu = s.friction;
  return law;
}

}  // namespace jamlab
