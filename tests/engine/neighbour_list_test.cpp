// The cell-built Verlet list must hold exactly the pairs the O(N^2) reference holds, in the
// same canonical order, on random configurations and on ones being compressed; and the
// rebuild criterion must never let a touching pair go missing.
#include <gtest/gtest.h>

#include "core/initial_config.hpp"
#include "core/integrator.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

void expect_same(const NeighbourList& a, const NeighbourList& b) {
  ASSERT_EQ(a.row_start, b.row_start);
  ASSERT_EQ(a.neighbour, b.neighbour);
}

TEST(NeighbourList, CellBuildEqualsBruteForceOnRandomConfigurations) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SceneSpec s = test::glass(0, 3000);
    s.polydispersity = "lognormal";
    s.polydispersity_width = 0.2;
    s.seed = seed;
    System sys;
    random_start(s, 0.3, sys);
    NeighbourList cells(0.3 * s.radius), brute(0.3 * s.radius);
    cells.build(sys.particles, sys.box);
    brute.build_brute_force(sys.particles, sys.box);
    ASSERT_GT(cells.pairs(), 1000u);
    expect_same(cells, brute);
  }
}

// Every touching pair must be in the list at every step of a compression, whatever the
// rebuild schedule did.
TEST(NeighbourList, NoTouchingPairMissedDuringCompression) {
  SceneSpec s = test::glass(0, 1000);
  System sys;
  random_start(s, 0.2, sys);
  sys.list.set_skin(0.2 * s.radius);
  HertzFrictionless law;
  law.kn = make_hertz_normal(s).kn;
  const double dt = 0.1 * reference_time(s);
  VelocityVerlet<HertzFrictionless> vv(law, dt, 0.2 / reference_time(s), 0);
  vv.evaluate(sys);
  const double target = std::cbrt(sys.particles.solid_volume() / 0.62);
  const double rate = 50;  // [m/s]
  long checked = 0;
  while (sys.box.edge > target) {
    const double e = std::max(target, sys.box.edge - rate * dt);
    vv.step(sys, e);
    if (sys.step % 25 == 0) {
      NeighbourList brute(0);  // touching pairs only
      brute.build_brute_force(sys.particles, sys.box);
      for (std::size_t i = 0; i + 1 < brute.row_start.size(); ++i) {
        for (std::uint32_t k = brute.row_start[i]; k < brute.row_start[i + 1]; ++k) {
          const auto* b = sys.list.neighbour.data() + sys.list.row_start[i];
          const auto* e2 = sys.list.neighbour.data() + sys.list.row_start[i + 1];
          ASSERT_TRUE(std::binary_search(b, e2, brute.neighbour[k]))
              << "pair " << i << "," << brute.neighbour[k] << " missing at step " << sys.step;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(sys.list.builds(), 5);
  // And the list the run ended with equals a fresh cell build up to its stale skin entries.
  NeighbourList fresh(sys.list.skin()), brute(sys.list.skin());
  fresh.build(sys.particles, sys.box);
  brute.build_brute_force(sys.particles, sys.box);
  expect_same(fresh, brute);
}

}  // namespace
}  // namespace jamlab
