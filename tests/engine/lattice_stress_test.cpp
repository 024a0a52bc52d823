// Pressure of a compressed simple cubic lattice. With spacing a < 2R, every particle has six
// contacts, one pair per particle along each axis, each with overlap xi = (2R - a)/2 and force
// F = F_n(xi, R). Then sigma_ab = (1/V) sum_pairs d_a F_b = (N a F / (N a^3)) delta_ab, so the
// stress is isotropic with P = F / a^2 and no shear components.
#include <gtest/gtest.h>

#include "core/pair_kernel.hpp"
#include "core/snapshot.hpp"
#include "measure/stress.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

template <class Law>
void check_lattice(const Law& law, double radius, double overlap_ratio) {
  const int k = 6;  // 6^3 particles
  const double a = 2 * radius * (1 - overlap_ratio);
  System sys;
  sys.box.edge = k * a;
  sys.particles.resize(k * k * k, Law::kTangential);
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z) {
        const std::size_t i = (static_cast<std::size_t>(x) * k + y) * k + z;
        sys.particles.pos[i] = {(x + 0.5) * a, (y + 0.5) * a, (z + 0.5) * a};
        sys.particles.radius[i] = radius;
      }
  sys.particles.set_masses(1000);
  sys.list.set_skin(0.05 * radius);
  sys.list.build(sys.particles, sys.box);
  if constexpr (Law::kTangential) sys.history.reset(sys.list);
  const ForceTally t = compute_contact_forces(sys.particles, sys.box, sys.list,
                                              Law::kTangential ? &sys.history : nullptr, law, 1e-9);
  const double xi = 0.5 * (2 * radius - a);
  const double f = law.normal(xi, radius);
  const double v = sys.box.volume();
  EXPECT_EQ(t.contacts, 3L * k * k * k);
  EXPECT_NEAR(t.virial_trace / (3 * v), f / (a * a), 1e-12 * f / (a * a));
  // The full tensor, as result.json reports it, from the contacts of the same state.
  const measure::StressResult s = measure::measure_stress(snapshot(sys, law, 0.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(s.contact(i, j), i == j ? f / (a * a) : 0.0, 1e-12 * f / (a * a));
  for (const Vec3& fi : sys.particles.force) EXPECT_LT(norm(fi), 1e-9 * f);  // balanced
}

TEST(LatticeStress, SimpleCubicHertz) {
  HertzFrictionless law;
  law.kn = make_hertz_normal(test::glass(0)).kn;
  check_lattice(law, 1e-4, 1e-3);
}

TEST(LatticeStress, SimpleCubicHertzMindlinAtRest) {
  check_lattice(make_hertz_mindlin<true>(test::glass(0.3)), 1e-4, 1e-3);
}

TEST(LatticeStress, SimpleCubicEmulsion) {
  SceneSpec s;
  s.surface_tension = 9.8e-3;
  check_lattice(make_emulsion_nonlinear(s), 1e-6, 0.02);
  check_lattice(make_emulsion_linear(s), 1e-6, 0.02);
}

}  // namespace
}  // namespace jamlab
