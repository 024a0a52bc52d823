// Head-on impact of two identical elastic spheres against Hertz theory (Johnson, Contact
// Mechanics, Sec. 11.1): delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
// t_c = 2.9433 delta_max / v, F_max = (4/3) E* sqrt(R*) delta_max^(3/2), with v the approach
// speed, m* = m/2, R* = R/2 and E* = E / (2 (1 - nu^2)) = G / (1 - nu).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/integrator.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

template <class Law>
void check_impact(const Law& law, const SceneSpec& s, bool rotational) {
  const double v = 1.0;  // approach speed [m/s]
  System sys = test::two_spheres(s, 2 * s.radius + 1e-7, rotational);
  sys.particles.vel = {{0.5 * v, 0, 0}, {-0.5 * v, 0, 0}};
  const double m = sys.particles.mass[0];
  const double e_star = s.shear_modulus / (1 - s.poisson_ratio);
  const double r_star = 0.5 * s.radius, m_star = 0.5 * m;
  const double delta_max = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  const double t_c = 2.9433 * delta_max / v;
  const double f_max = (4.0 / 3.0) * e_star * std::sqrt(r_star) * std::pow(delta_max, 1.5);

  const double dt = t_c / 4000;
  VelocityVerlet<Law> vv(law, dt, 0, 0);
  vv.evaluate(sys);
  const double ke0 = 0.5 * m * (0.25 * v * v) * 2;
  double first = -1, last = -1, max_overlap = 0, max_force = 0;
  for (long k = 0; k < 20000; ++k) {
    const StepReport r = vv.step(sys);
    if (r.tally.contacts > 0) {
      if (first < 0) first = sys.time - dt;  // contact began within the previous step
      last = sys.time;
      max_overlap = std::max(max_overlap, 2 * r.tally.max_overlap);
      max_force = std::max(max_force, std::abs(sys.particles.force[0].x));
    } else if (first >= 0) {
      break;
    }
  }
  ASSERT_GT(first, 0);
  // The contact starts and ends inside a step: interpolate to mid-step, error dt/t_c.
  const double duration = last - first - dt;
  EXPECT_NEAR(duration / t_c, 1.0, 0.005);
  EXPECT_NEAR(max_overlap / delta_max, 1.0, 0.005);
  EXPECT_NEAR(max_force / f_max, 1.0, 0.005);
  const double ke = 0.5 * m *
                    (dot(sys.particles.vel[0], sys.particles.vel[0]) +
                     dot(sys.particles.vel[1], sys.particles.vel[1]));
  EXPECT_NEAR(ke / ke0, 1.0, 1e-4);
  // Separation: velocities reversed.
  EXPECT_LT(sys.particles.vel[0].x, 0);
}

TEST(HertzImpact, FrictionlessMatchesHertzTheory) {
  const SceneSpec s = test::glass(0);
  HertzFrictionless law;
  law.kn = make_hertz_normal(s).kn;
  check_impact(law, s, false);
}

TEST(HertzImpact, HertzMindlinHeadOnHasNoTangentialForce) {
  const SceneSpec s = test::glass(0.3);
  check_impact(make_hertz_mindlin<true>(s), s, true);
}

}  // namespace
}  // namespace jamlab
