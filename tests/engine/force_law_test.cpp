// Force laws against their formulas (paper Eqs. 1 and 8 and the linear Princen law), energy
// as the integral of force, and stiffness as its derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/force_laws.hpp"
#include "core/scene_physics.hpp"

namespace jamlab {
namespace {

TEST(ForceLaws, EmulsionNonlinearUsesTheMicrometreConvention) {
  EmulsionNonlinear law;
  law.sigma = 9.8e-3;
  // R = 2 um, xi = 10 nm: f = 1.23 sigma l0 (R/l0)^0.28 (xi/l0)^1.28 with l0 = 1 um.
  const double expected = 1.23 * 9.8e-3 * 1e-6 * std::pow(2.0, 0.28) * std::pow(0.01, 1.28);
  EXPECT_NEAR(law.normal(1e-8, 2e-6) / expected, 1.0, 1e-14);
  // For 1-um droplets it equals the homogeneous form 1.23 sigma xi (xi/R)^0.28.
  const double xi = 3e-8, r = 1e-6;
  EXPECT_NEAR(law.normal(xi, r) / (1.23 * 9.8e-3 * xi * std::pow(xi / r, 0.28)), 1.0, 1e-14);
}

TEST(ForceLaws, EmulsionLinearIsFourPiSigmaXi) {
  SceneSpec s;
  s.surface_tension = 9.8e-3;
  const EmulsionLinear law = make_emulsion_linear(s);
  EXPECT_DOUBLE_EQ(law.normal(2e-8, 1e-6), 4 * std::numbers::pi * 9.8e-3 * 2e-8);
}

TEST(ForceLaws, HertzMindlinConstants) {
  SceneSpec s;
  s.shear_modulus = 29e9;
  s.poisson_ratio = 0.2;
  s.friction = 0.3;
  const auto law = make_hertz_mindlin<true>(s);
  EXPECT_DOUBLE_EQ(law.kn, 4 * 29e9 / 0.8);
  EXPECT_DOUBLE_EQ(law.kt, 8 * 29e9 / 1.8);
  EXPECT_DOUBLE_EQ(law.normal(1e-7, 1e-4),
                   (2.0 / 3.0) * law.kn * std::sqrt(1e-4) * std::pow(1e-7, 1.5));
}

// U(xi) = integral of F d(2 xi) and k = dF/d(2 xi), checked by quadrature and differences.
template <class Law>
void check_energy_and_stiffness(const Law& law, double r, double xi) {
  const int m = 20000;
  double u = 0;
  for (int k = 0; k < m; ++k) u += law.normal((k + 0.5) * xi / m, r) * 2 * xi / m;
  EXPECT_NEAR(law.energy(xi, r) / u, 1.0, 1e-6);
  const double h = 1e-6 * xi;
  const double k_num = (law.normal(xi + h, r) - law.normal(xi - h, r)) / (4 * h);
  EXPECT_NEAR(law.stiffness(xi, r) / k_num, 1.0, 1e-6);
}

TEST(ForceLaws, EnergyIsTheIntegralOfForceAndStiffnessItsDerivative) {
  HertzNormal h;
  h.kn = 1.45e11;
  check_energy_and_stiffness(h, 1e-4, 1e-7);
  EmulsionNonlinear e;
  e.sigma = 9.8e-3;
  check_energy_and_stiffness(e, 1e-6, 1e-8);
  EmulsionLinear l;
  l.k = 0.12;
  check_energy_and_stiffness(l, 1e-6, 1e-8);
}

}  // namespace
}  // namespace jamlab
