#pragma once
// Small hand-built scenes shared by the engine tests.
#include <cmath>
#include <numbers>

#include "core/job.hpp"
#include "core/scene_physics.hpp"
#include "core/system.hpp"

namespace jamlab::test {

// The paper's glass beads, with friction mu (0 frictionless, inf for mu = infinity).
inline SceneSpec glass(double mu, long long n = 2) {
  SceneSpec s;
  s.material = "glass_beads";
  s.force_law = ForceLawKind::kHertzMindlin;
  s.n = n;
  s.radius = 1e-4;
  s.density = 2000;
  s.shear_modulus = 29e9;
  s.poisson_ratio = 0.2;
  s.friction = mu;
  return s;
}

// Two equal spheres on the x axis of a large box, centre distance `distance` [m].
inline System two_spheres(const SceneSpec& s, double distance, bool rotational) {
  System sys;
  sys.box.edge = 40 * s.radius;
  sys.particles.resize(2, rotational);
  sys.particles.radius = {s.radius, s.radius};
  sys.particles.set_masses(s.density);
  const double c = 0.5 * sys.box.edge;
  sys.particles.pos = {{c - 0.5 * distance, c, c}, {c + 0.5 * distance, c, c}};
  sys.list.set_skin(0.2 * s.radius);
  return sys;
}

}  // namespace jamlab::test
