// A frictionless, undamped packing must conserve kinetic plus elastic energy: velocity
// Verlet is symplectic, so the error oscillates with amplitude O((omega dt)^2) and does not
// drift. Measured at the default time step (0.1 t_ref) over 1e4 steps: largest relative
// excursion 1.4e-4 for Hertz grains, 2.4e-4 for linear droplets; asserted below 5e-4.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/checkpoint.hpp"
#include "core/initial_config.hpp"
#include "core/integrator.hpp"
#include "core/random_stream.hpp"
#include "core/snapshot.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

template <class Law>
void check_energy(const Law& law, const SceneSpec& s, double phi) {
  System sys;
  random_start(s, 0.25, sys);
  sys.list.set_skin(0.2 * s.radius);
  const double t_ref = reference_time(s), dt = 0.1 * t_ref;
  {  // Prepare an overcompressed packing with damping on.
    VelocityVerlet<Law> prep(law, dt, 0.5 / t_ref, 0);
    prep.evaluate(sys);
    const double target = std::cbrt(sys.particles.solid_volume() / phi);
    const double rate = 0.2 * s.radius / (20 * dt);  // 0.2 R every 20 steps
    while (sys.box.edge > target) prep.step(sys, std::max(target, sys.box.edge - rate * dt));
    for (int k = 0; k < 2000; ++k) prep.step(sys);
  }
  // Stir it: random velocities of the size the contacts can hold.
  RandomStream rng(11);
  for (Vec3& v : sys.particles.vel)
    v = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} *
        (0.01 * s.radius / t_ref);
  VelocityVerlet<Law> vv(law, dt, 0, 0);
  ForceTally t = vv.evaluate(sys);
  auto energy = [&](const ForceTally&) {
    double ke = 0;
    for (std::size_t i = 0; i < sys.particles.size(); ++i)
      ke += 0.5 * sys.particles.mass[i] * dot(sys.particles.vel[i], sys.particles.vel[i]);
    return ke + contact_energy(sys, law);
  };
  const double e0 = energy(t);
  ASSERT_GT(t.contacts, static_cast<long>(2 * sys.particles.size()));
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const StepReport r = vv.step(sys);
    worst = std::max(worst, std::abs(energy(r.tally) - e0) / e0);
  }
  EXPECT_LT(worst, 5e-4) << "relative energy excursion " << worst;
  std::printf("relative energy excursion over 1e4 steps: %.3g\n", worst);
}

TEST(EnergyConservation, FrictionlessHertzPackingAtDefaultTimeStep) {
  SceneSpec s = test::glass(0, 500);
  HertzFrictionless law;
  law.kn = make_hertz_normal(s).kn;
  check_energy(law, s, 0.66);
}

TEST(EnergyConservation, LinearDropletPackingAtDefaultTimeStep) {
  SceneSpec s;
  s.force_law = ForceLawKind::kEmulsionLinear;
  s.n = 500, s.radius = 1e-6, s.density = 1000, s.surface_tension = 9.8e-3;
  check_energy(make_emulsion_linear(s), s, 0.68);
}

}  // namespace
}  // namespace jamlab
