// The incremental Mindlin law at fixed normal overlap (paper Eq. 2 and the Coulomb cut-off
// Eq. 4), and frame indifference of the tangential spring under rigid rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/pair_kernel.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

constexpr double kR = 1e-4;
constexpr double kXi = 1e-7;  // half overlap [m]

struct Rig {
  SceneSpec scene = test::glass(0.3);
  System sys = test::two_spheres(scene, 2 * kR - 2 * kXi, true);
  HertzMindlin<true> law = make_hertz_mindlin<true>(scene);
  Rig() { sys.list.build(sys.particles, sys.box), sys.history.reset(sys.list); }

  // One evaluation with particle 0 sliding at vy [m/s] along y for dt [s]; returns F_t,y on 0.
  double push(double vy, double dt) {
    sys.particles.vel[0] = {0, vy, 0};
    compute_contact_forces(sys.particles, sys.box, sys.list, &sys.history, law, dt);
    return sys.history.spring[0].y;
  }
};

TEST(MindlinTangential, FollowsStiffnessThenSlidesAtCoulombThenUnloadsIncrementally) {
  Rig rig;
  const double r_eff = kR;  // equal spheres: R = 2 R1 R2 / (R1 + R2) = R1
  const double fn = rig.law.normal(kXi, r_eff);
  const double kt = rig.law.kt * std::sqrt(r_eff * kXi);  // dF_t / ds
  const double v = 1e-3, dt = 1e-9;
  const double ds = 0.5 * v * dt;  // 2s is the relative displacement
  const double limit = 0.3 * fn;
  const long stick_steps = static_cast<long>(limit / (kt * ds));
  ASSERT_GT(stick_steps, 100);
  // Loading: |F_t| = k_t (R xi)^1/2 s, opposing the motion of particle 0.
  for (long k = 1; k <= stick_steps / 2; ++k) {
    const double ft = rig.push(v, dt);
    ASSERT_NEAR(ft, -kt * ds * k, 1e-12 * limit) << "step " << k;
  }
  // Sliding: held at mu F_n.
  for (long k = 0; k < stick_steps; ++k) rig.push(v, dt);
  EXPECT_NEAR(rig.push(v, dt), -limit, 1e-12 * limit);
  // Unloading from the Coulomb limit with the same stiffness, then reloading the other way.
  for (long k = 1; k <= stick_steps; ++k) {
    const double ft = rig.push(-v, dt);
    ASSERT_NEAR(ft, -limit + kt * ds * k, 1e-9 * limit) << "unload step " << k;
  }
  for (long k = 0; k < 2 * stick_steps; ++k) rig.push(-v, dt);
  EXPECT_NEAR(rig.push(-v, dt), limit, 1e-12 * limit);
  // The normal force is untouched by tangential history.
  EXPECT_NEAR(rig.sys.particles.force[0].x, -fn, 1e-12 * fn);
}

TEST(MindlinTangential, InfiniteFrictionNeverSlides) {
  SceneSpec s = test::glass(std::numeric_limits<double>::infinity());
  System sys = test::two_spheres(s, 2 * kR - 2 * kXi, true);
  auto law = make_hertz_mindlin<false>(s);
  sys.list.build(sys.particles, sys.box), sys.history.reset(sys.list);
  const double kt = law.kt * std::sqrt(kR * kXi), v = 1e-3, dt = 1e-9;
  const double fn = law.normal(kXi, kR);
  sys.particles.vel[0] = {0, 0, v};
  const long steps = static_cast<long>(3 * fn / (kt * 0.5 * v * dt));  // far past mu = 1
  for (long k = 0; k < steps; ++k)
    compute_contact_forces(sys.particles, sys.box, sys.list, &sys.history, law, dt);
  EXPECT_NEAR(sys.history.spring[0].z, -kt * 0.5 * v * dt * steps, 1e-9 * fn);
  EXPECT_GT(std::abs(sys.history.spring[0].z), 2.9 * fn);
}

TEST(MindlinTangential, TorquesFollowFromTheTangentialForce) {
  Rig rig;
  for (int k = 0; k < 50; ++k) rig.push(1e-3, 1e-9);
  const Particles& p = rig.sys.particles;
  const double ft = rig.sys.history.spring[0].y;
  const double arm = kR - kXi;  // centre to contact plane
  // Contact point of 0 sits at +x; force along y: torque z = arm * F_t,y on both.
  EXPECT_NEAR(p.torque[0].z, arm * ft, 1e-12 * std::abs(arm * ft));
  EXPECT_NEAR(p.torque[1].z, arm * ft, 1e-12 * std::abs(arm * ft));
}

// A stuck pair turning rigidly about z: the spring rotates with the pair and keeps its
// length; it must not grow (no spurious tangential displacement) or shrink.
TEST(MindlinTangential, RigidRotationKeepsTangentialForceMagnitude) {
  Rig rig;
  for (int k = 0; k < 200; ++k) rig.push(1e-3, 1e-9);  // load a spring along y
  rig.sys.particles.vel[0] = Vec3{};
  const double f0 = norm(rig.sys.history.spring[0]);
  ASSERT_GT(f0, 0);
  Particles& p = rig.sys.particles;
  const Vec3 centre = (p.pos[0] + p.pos[1]) * 0.5;
  const double omega = 2e4, dt = 1e-9;  // [rad/s]: a quarter turn in about 8e4 steps
  const Vec3 w{0, 0, omega};
  const Vec3 r0 = p.pos[0] - centre, r1 = p.pos[1] - centre;
  const long steps = 80000;
  for (long k = 1; k <= steps; ++k) {
    const double a = omega * dt * k, c = std::cos(a), s = std::sin(a);
    const Vec3 q0{c * r0.x - s * r0.y, s * r0.x + c * r0.y, r0.z};
    const Vec3 q1{c * r1.x - s * r1.y, s * r1.x + c * r1.y, r1.z};
    p.pos = {centre + q0, centre + q1};
    p.vel = {cross(w, q0), cross(w, q1)};
    p.omega = {w, w};
    compute_contact_forces(p, rig.sys.box, rig.sys.list, &rig.sys.history, rig.law, dt);
  }
  const Vec3 s = rig.sys.history.spring[0];
  const Vec3 n = (p.pos[0] - p.pos[1]) * (1 / norm(p.pos[0] - p.pos[1]));
  EXPECT_NEAR(norm(s) / f0, 1.0, 1e-6);
  EXPECT_NEAR(dot(s, n) / f0, 0.0, 1e-6);  // stays in the tangent plane
  // The pair turned by 1.6 rad and the spring, loaded along -y, turned with it.
  const double a = omega * dt * steps;
  EXPECT_NEAR(s.x / f0, std::sin(a), 1e-3);
  EXPECT_NEAR(s.y / f0, -std::cos(a), 1e-3);
}

}  // namespace
}  // namespace jamlab
