// Newton's third law and angular momentum balance of the contact forces, on a random
// frictional cluster well inside a large box (so that x cross F is defined).
#include <gtest/gtest.h>

#include "core/pair_kernel.hpp"
#include "core/random_stream.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

TEST(ContactForces, NetForceAndNetTorqueVanish) {
  SceneSpec s = test::glass(0.3, 200);
  System sys;
  sys.box.edge = 100 * s.radius;
  const std::size_t n = 200;
  sys.particles.resize(n, true);
  RandomStream rng(7);
  for (std::size_t i = 0; i < n; ++i) {
    sys.particles.radius[i] = s.radius * (0.8 + 0.4 * rng.uniform());
    // A dense blob in the middle third of the box: many overlaps.
    sys.particles.pos[i] =
        Vec3{0.5, 0.5, 0.5} * sys.box.edge +
        Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * (9 * s.radius);
    sys.particles.vel[i] = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    sys.particles.omega[i] =
        Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * 1e4;
  }
  sys.particles.set_masses(s.density);
  sys.list.set_skin(0.1 * s.radius);
  sys.list.build(sys.particles, sys.box);
  sys.history.reset(sys.list);
  auto law = make_hertz_mindlin<true>(s);
  ForceTally t;
  for (int k = 0; k < 20; ++k)  // build up tangential springs, some at the Coulomb limit
    t = compute_contact_forces(sys.particles, sys.box, sys.list, &sys.history, law, 1e-9);
  ASSERT_GT(t.contacts, 300);
  Vec3 net_force, net_torque;
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    net_force += sys.particles.force[i];
    net_torque += cross(sys.particles.pos[i], sys.particles.force[i]) + sys.particles.torque[i];
    scale = std::max(scale, norm(sys.particles.force[i]));
  }
  const double arm = sys.box.edge;
  EXPECT_LT(norm(net_force), 1e-12 * scale * n);
  EXPECT_LT(norm(net_torque), 1e-12 * scale * arm * n);
}

}  // namespace
}  // namespace jamlab
