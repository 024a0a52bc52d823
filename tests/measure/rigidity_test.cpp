#include "measure/rigidity.hpp"

#include <gtest/gtest.h>

#include "lattices.hpp"

namespace jamlab::measure {
namespace {

// Simple cubic, 4^3 particles: 192 contacts against the frictionless count 3 * 63 + 1 = 190.
TEST(Rigidity, SimpleCubicPassesTheCountAndFailsItThreeContactsShort) {
  Packing p = testing::simple_cubic(4, 1e-3, 1e-6, 1.0);
  RigidityCount r = count_rigidity(p);
  EXPECT_EQ(r.particles, 64);
  EXPECT_EQ(r.contacts, 192);
  EXPECT_EQ(r.needed, 190);
  EXPECT_TRUE(r.rigid());
  p.contacts.resize(p.contacts.size() - 3);  // three different grains lose one of six
  r = count_rigidity(p);
  EXPECT_EQ(r.particles, 64);  // no particle fell under 4 contacts
  EXPECT_EQ(r.contacts, 189);
  EXPECT_FALSE(r.rigid());
}

// K5 plus a pendant pair (see the coordination test): frictionless, the rattlers leave K5
// (10 contacts, 5 grains, needs 13); frictional (threshold 2), six grains stay with 13 contacts
// against 2 * 6 - 1 = 11.
std::vector<std::pair<int, int>> k5_and_pendant() {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < 5; ++i) {
    for (int j = i + 1; j < 5; ++j) e.push_back({i, j});
  }
  e.insert(e.end(), {{5, 0}, {1, 5}, {5, 2}, {6, 5}});
  return e;
}

TEST(Rigidity, FrictionLowersTheCount) {
  const RigidityCount smooth = count_rigidity(testing::graph_packing(8, k5_and_pendant(), 0.0));
  EXPECT_EQ(smooth.particles, 5);
  EXPECT_EQ(smooth.contacts, 10);
  EXPECT_EQ(smooth.needed, 13);
  EXPECT_FALSE(smooth.rigid());
  const RigidityCount rough = count_rigidity(testing::graph_packing(8, k5_and_pendant(), 0.5));
  EXPECT_EQ(rough.particles, 6);
  EXPECT_EQ(rough.contacts, 13);
  EXPECT_EQ(rough.needed, 11);
  EXPECT_TRUE(rough.rigid());
}

TEST(Rigidity, NoContactsIsNeverRigid) {
  const RigidityCount r = count_rigidity(testing::graph_packing(4, {}, 0.0));
  EXPECT_EQ(r.particles, 0);
  EXPECT_FALSE(r.rigid());
}

}  // namespace
}  // namespace jamlab::measure
