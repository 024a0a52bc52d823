#include "measure/stress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lattices.hpp"

namespace jamlab::measure {
namespace {

// Two particles on the x axis, 0 at x0 - a/2 and 1 at x0 + a/2, one contact (i = 0, j = 1):
// branch = x_0 - x_1 = (-a, 0, 0); the repulsive normal force on 0 is fn = (-F, 0, 0) and a
// tangential force ft = (0, T, 0). sigma_ij = (1/V) b_i (fn + ft)_j gives
// sigma_xx = (-a)(-F) / V = a F / V, sigma_xy = (-a) T / V, all else 0; pressure = a F / (3 V).
TEST(Stress, TwoParticlesMatchHandDerivation) {
  const double box = 1e-2, a = 1.9e-3, force = 3.5, t = 0.7;
  Packing p;
  p.box = box;
  p.position = {{box / 2 - a / 2, box / 2, box / 2}, {box / 2 + a / 2, box / 2, box / 2}};
  p.radius = {1e-3, 1e-3};
  Contact c;
  c.i = 0;
  c.j = 1;
  c.branch = {-a, 0, 0};
  c.overlap = 0.05e-3;
  c.fn = {-force, 0, 0};
  c.ft = {0, t, 0};
  p.contacts = {c};
  const double volume = box * box * box;
  const StressResult s = measure_stress(p);
  EXPECT_DOUBLE_EQ(s.volume, volume);
  EXPECT_DOUBLE_EQ(s.contact(0, 0), a * force / volume);
  EXPECT_DOUBLE_EQ(s.contact(0, 1), -a * t / volume);
  EXPECT_EQ(s.contact(1, 1), 0);
  EXPECT_EQ(s.contact(1, 0), 0);
  EXPECT_EQ(s.contact(2, 2), 0);
  EXPECT_DOUBLE_EQ(s.pressure, a * force / (3 * volume));
  EXPECT_FALSE(s.kinetic.has_value());
}

// Simple cubic, n^3 particles, edge a, L = n a, V = n^3 a^3, 3 n^3 contacts: n^3 along each
// axis, each |branch| = a with the force F along the branch. sigma_xx = n^3 a F / V = F / a^2,
// likewise yy and zz, off-diagonal 0; pressure = F / a^2.
TEST(Stress, SimpleCubicPressureIsForceOverFaceArea) {
  const double a = 2e-3, force = 1.25;
  const Packing p = testing::simple_cubic(4, a, 1e-6, force);
  ASSERT_EQ(p.contacts.size(), 3u * 64u);
  const StressResult s = measure_stress(p);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        EXPECT_NEAR(s.contact(i, j), force / (a * a), 1e-12 * force / (a * a));
      } else {
        EXPECT_NEAR(s.contact(i, j), 0, 1e-12 * force / (a * a));
      }
    }
  }
  EXPECT_NEAR(s.pressure, force / (a * a), 1e-12 * force / (a * a));
}

// One moving particle, mass m, velocity (v, 0, 0): kinetic_xx = m v^2 / V, the rest 0.
TEST(Stress, KineticPartReportedSeparately) {
  Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 1.0);
  p.velocity.assign(p.size(), Vec{0, 0, 0});
  p.mass.assign(p.size(), 2e-6);
  p.velocity[4] = {0.3, 0, 0};
  const double volume = p.box * p.box * p.box;
  const StressResult s = measure_stress(p);
  ASSERT_TRUE(s.kinetic.has_value());
  EXPECT_DOUBLE_EQ((*s.kinetic)(0, 0), 2e-6 * 0.09 / volume);
  EXPECT_EQ((*s.kinetic)(1, 1), 0);
  EXPECT_DOUBLE_EQ(*s.kinetic_pressure, 2e-6 * 0.09 / (3 * volume));
  const nlohmann::json j = to_json(s);
  EXPECT_DOUBLE_EQ(j["kinetic_pressure"].get<double>(), *s.kinetic_pressure);
}

// sum_p V_p sigma_p must give back V sigma: each contact's dyad is split in halves.
TEST(Stress, PerParticleStressSumsToTotal) {
  const Packing p = testing::fcc(3, 2e-3, 1e-6, 0.8);
  const StressResult total = measure_stress(p);
  const auto per = per_particle_stress(p);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double r = p.radius[k];
    sum += per[k] * (4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  EXPECT_LT((sum / total.volume - total.contact).norm(), 1e-12 * total.contact.norm());
}

}  // namespace
}  // namespace jamlab::measure
