// Where velocity Verlet fails, against theory. For a linear contact the equations of motion
// are linear, and the scheme is stable exactly while omega dt < 2 for the highest normal mode.
// A compressed FCC lattice of linear droplets has a known highest mode: with nearest-neighbour
// springs of stiffness k = dF/dr, the longitudinal mode at the X point of the Brillouin zone,
// q = (2 pi / a)(1, 0, 0). Its dynamical matrix element is sum_j k n_x^2 (1 - cos q.r_j) / m:
// the eight neighbours with n_x^2 = 1/2 sit at q.r = +-pi, so omega_max^2 = 8 k / m (the
// prestress adds a relative -xi/R, here 1e-3, to transverse terms only). The tests step the
// lattice, undamped and unguarded, on both sides of dt = 2 / omega_max, and check that the
// worker's guard, which must stop a run before it produces garbage, is never optimistic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/integrator.hpp"
#include "core/random_stream.hpp"
#include "core/scene_physics.hpp"
#include "core/stiffest_mode.hpp"

namespace jamlab {
namespace {

constexpr double kRadius = 1e-6, kDensity = 1000, kSigma = 9.8e-3;
constexpr double kStrain = 1e-3;  // overlap: nearest neighbours at 2 R (1 - kStrain)

SceneSpec linear_droplets() {
  SceneSpec s;
  s.force_law = ForceLawKind::kEmulsionLinear;
  s.radius = kRadius, s.density = kDensity, s.surface_tension = kSigma;
  return s;
}

// cells^3 conventional FCC cells, nearest neighbours at 2 R (1 - kStrain), at rest except for
// random velocities of amplitude v0 [m/s].
System fcc_lattice(int cells, double v0) {
  System sys;
  const double a = 2 * std::numbers::sqrt2 * kRadius * (1 - kStrain);
  sys.box.edge = cells * a;
  const int n = 4 * cells * cells * cells;
  sys.particles.resize(n, false);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  RandomStream rng(5);
  int i = 0;
  for (int x = 0; x < cells; ++x)
    for (int y = 0; y < cells; ++y)
      for (int z = 0; z < cells; ++z)
        for (const auto& b : basis) {
          sys.particles.pos[i] = Vec3{(x + b[0]) * a, (y + b[1]) * a, (z + b[2]) * a};
          sys.particles.vel[i] =
              Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * v0;
          sys.particles.radius[i] = kRadius;
          ++i;
        }
  sys.particles.set_masses(kDensity);
  sys.list.set_skin(0.2 * kRadius);
  return sys;
}

// The exact highest frequency of the lattice [rad/s].
double omega_max(const System& sys, const EmulsionLinear& law) {
  const double k = law.stiffness(kRadius * kStrain, kRadius);  // dF/dr [N/m]
  return std::sqrt(8 * k / sys.particles.mass[0]);
}

// Largest speed reached over `steps` steps of undamped velocity Verlet at omega_max dt = w,
// relative to the largest initial speed; infinity if the numbers stop being finite.
double speed_growth(double w, int steps) {
  const EmulsionLinear law = make_emulsion_linear(linear_droplets());
  System sys = fcc_lattice(4, 1e-9);
  const double dt = w / omega_max(sys, law);
  double v_start = 0;
  for (const Vec3& v : sys.particles.vel) v_start = std::max(v_start, std::sqrt(dot(v, v)));
  VelocityVerlet<EmulsionLinear> vv(law, dt, 0, 0);
  vv.evaluate(sys);
  double v_max = 0;
  for (int k = 0; k < steps; ++k) {
    const StepReport r = vv.step(sys);
    if (!std::isfinite(r.max_speed2)) return INFINITY;
    v_max = std::max(v_max, std::sqrt(r.max_speed2));
  }
  return v_max / v_start;
}

TEST(VerletStability, LinearContactLatticeIsStableJustBelowOmegaDtTwo) {
  const double growth = speed_growth(1.98, 5000);
  std::printf("omega_max dt = 1.98: largest speed / initial = %.3g over 5000 steps\n", growth);
  // Stable means bounded: the discrete oscillation may exceed the initial speed by a fixed
  // factor near the limit (1.45 measured), never grow. Above the limit it grows 1e6 in 200.
  EXPECT_LT(growth, 20);
}

TEST(VerletStability, LinearContactLatticeBlowsUpJustAboveOmegaDtTwo) {
  // At 2.02 the unstable mode grows by 1.33 per step: 1e6 well within 200 steps.
  const double growth = speed_growth(2.02, 200);
  std::printf("omega_max dt = 2.02: largest speed / initial = %.3g over 200 steps\n", growth);
  EXPECT_GT(growth, 1e6);
}

// The guard's estimate (Gershgorin) may be pessimistic but never optimistic: for the lattice
// it lies at or above the exact omega_max, so no step the guard lets pass is unstable, and
// for an isolated pair, where the bound is exact, it equals the pair's frequency.
TEST(VerletStability, GuardEstimateBoundsTheExactHighestMode) {
  const EmulsionLinear law = make_emulsion_linear(linear_droplets());
  System lattice = fcc_lattice(4, 0);
  VelocityVerlet<EmulsionLinear> vv(law, 1e-12, 0, 0);
  vv.evaluate(lattice);
  const double exact = omega_max(lattice, law);
  const double bound = stiffest_mode_omega(lattice, law);
  std::printf("FCC: Gershgorin omega / exact omega_max = %.4f\n", bound / exact);
  EXPECT_GE(bound, exact);
  EXPECT_LT(bound, 2 * exact);  // and not uselessly so (sqrt(3) for this lattice)

  System pair;
  pair.box.edge = 40 * kRadius;
  pair.particles.resize(2, false);
  pair.particles.radius = {kRadius, kRadius};
  pair.particles.set_masses(kDensity);
  const double c = 20 * kRadius, d = 2 * kRadius * (1 - kStrain);
  pair.particles.pos = {{c - d / 2, c, c}, {c + d / 2, c, c}};
  pair.list.set_skin(0.2 * kRadius);
  VelocityVerlet<EmulsionLinear> vp(law, 1e-12, 0, 0);
  vp.evaluate(pair);
  // Two masses m on a spring k: omega^2 = 2 k / m.
  const double k = law.stiffness(kRadius * kStrain, kRadius);
  EXPECT_NEAR(stiffest_mode_omega(pair, law), std::sqrt(2 * k / pair.particles.mass[0]),
              1e-9 * std::sqrt(2 * k / pair.particles.mass[0]));
}

}  // namespace
}  // namespace jamlab
