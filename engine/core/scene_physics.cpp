#include "core/scene_physics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace jamlab {

double smallest_radius(const SceneSpec& s) {
  if (s.polydispersity == "list" && !s.radii.empty())
    return *std::min_element(s.radii.begin(), s.radii.end());
  if (s.polydispersity == "lognormal") return s.radius * std::exp(-3 * s.polydispersity_width);
  return s.radius;
}

HertzNormal make_hertz_normal(const SceneSpec& s) {
  HertzNormal h;
  h.kn = 4 * s.shear_modulus / (1 - s.poisson_ratio);
  return h;
}
EmulsionNonlinear make_emulsion_nonlinear(const SceneSpec& s) {
  EmulsionNonlinear e;
  e.sigma = s.surface_tension;
  return e;
}
EmulsionLinear make_emulsion_linear(const SceneSpec& s) {
  EmulsionLinear e;
  e.k = 4 * std::numbers::pi * s.surface_tension;
  return e;
}

double normal_force(const SceneSpec& s, double xi, double r) {
  switch (s.force_law) {
    case ForceLawKind::kHertzMindlin:
      return make_hertz_normal(s).normal(xi, r);
    case ForceLawKind::kEmulsionNonlinear:
      return make_emulsion_nonlinear(s).normal(xi, r);
    case ForceLawKind::kEmulsionLinear:
      return make_emulsion_linear(s).normal(xi, r);
  }
  return 0;
}

double pair_stiffness(const SceneSpec& s, double xi, double r) {
  switch (s.force_law) {
    case ForceLawKind::kHertzMindlin:
      return make_hertz_normal(s).stiffness(xi, r);
    case ForceLawKind::kEmulsionNonlinear:
      return make_emulsion_nonlinear(s).stiffness(xi, r);
    case ForceLawKind::kEmulsionLinear:
      return make_emulsion_linear(s).stiffness(xi, r);
  }
  return 0;
}

static double mass_of(const SceneSpec& s, double r) {
  return s.density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
}

double reference_time(const SceneSpec& s) {
  const double r = smallest_radius(s);
  if (s.force_law == ForceLawKind::kHertzMindlin)
    return 2 * r * std::sqrt(s.density / s.shear_modulus);
  // Contact stiffness df/dxi: 4 pi sigma for the linear law; for the nonlinear law its value at
  // xi = 0.1 R, the stiffest overlap the model is valid for (about 15x softer than linear).
  const double k = s.force_law == ForceLawKind::kEmulsionLinear
                       ? 4 * std::numbers::pi * s.surface_tension
                       : 1.28 * make_emulsion_nonlinear(s).normal(0.1 * r, r) / (0.1 * r);
  return std::sqrt(mass_of(s, r) / k);
}

double time_step(const SceneSpec& s, const ProtocolSpec& p) {
  return p.dt > 0 ? p.dt : p.dt_fraction * reference_time(s);
}

double default_damping(const SceneSpec& s) {
  // Tied to the linear contact period for both droplet laws, so that the drag is the same
  // whichever force law a droplet study picks.
  if (s.force_law == ForceLawKind::kHertzMindlin) return 0.02 / reference_time(s);
  SceneSpec linear = s;
  linear.force_law = ForceLawKind::kEmulsionLinear;
  return 0.02 / reference_time(linear);
}

double default_pressure_floor(const SceneSpec& s) {
  const double r = s.radius;
  return normal_force(s, 1e-6 * r, r) / (4 * r * r);
}

double default_kinetic_floor(const SceneSpec& s) {
  const double r = s.radius;
  return normal_force(s, 1e-6 * r, r) * 1e-6 * r;
}

double omega_dt(const SceneSpec& s, double dt, double overlap_ratio) {
  const double r = smallest_radius(s);
  // Two equal spheres: reduced mass m/2 on the spring dF/d(2 xi).
  const double k = pair_stiffness(s, overlap_ratio * r, r);
  return std::sqrt(k / (0.5 * mass_of(s, r))) * dt;
}

}  // namespace jamlab
