#include "measure/coordination.hpp"

#include <gtest/gtest.h>

#include "lattices.hpp"
#include "measure/contact_number_distribution.hpp"

namespace jamlab::measure {
namespace {

TEST(Coordination, SimpleCubicHasSixContactsPerParticle) {
  const Packing p = testing::simple_cubic(4, 1e-3, 1e-6, 1.0);
  const CoordinationResult c = measure_coordination(p, true);
  EXPECT_EQ(c.contacts, 3 * 64);
  EXPECT_DOUBLE_EQ(*c.z, 6.0);
  EXPECT_EQ(c.floaters, 0);
  EXPECT_EQ(c.floater_fraction, 0.0);
  EXPECT_EQ(c.rattlers, 0);
  EXPECT_DOUBLE_EQ(*c.z_no_rattlers, 6.0);
}

TEST(Coordination, FccHasTwelveContactsPerParticle) {
  const Packing p = testing::fcc(3, 1e-3, 1e-6, 1.0);
  const CoordinationResult c = measure_coordination(p, true);
  EXPECT_EQ(c.particles, 108);
  EXPECT_DOUBLE_EQ(*c.z, 12.0);
  EXPECT_EQ(c.floaters, 0);
  EXPECT_EQ(c.rattlers, 0);
}

// K5 on 0..4 (4 contacts each); 5 touches 0, 1, 2 and 6; 6 touches only 5; 7 floats.
// Frictionless (threshold 4): 6 goes first, which leaves 5 with 3 contacts, so 5 goes too;
// 0, 1, 2 fall back to 4 contacts and stay.
std::vector<std::pair<int, int>> cascade_edges() {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < 5; ++i) {
    for (int j = i + 1; j < 5; ++j) e.push_back({i, j});
  }
  e.insert(e.end(), {{5, 0}, {1, 5}, {5, 2}, {6, 5}});
  return e;
}

TEST(Coordination, RattlerRemovalCascadesFrictionless) {
  const Packing p = testing::graph_packing(8, cascade_edges(), 0.0);
  const auto removed = find_rattlers(p, 4);
  EXPECT_EQ(removed, (std::vector<bool>{false, false, false, false, false, true, true, true}));
  const CoordinationResult c = measure_coordination(p, true);
  EXPECT_EQ(c.contacts, 14);
  EXPECT_EQ(c.floaters, 1);
  EXPECT_DOUBLE_EQ(c.floater_fraction, 1.0 / 8);
  EXPECT_DOUBLE_EQ(*c.z, 2.0 * 14 / 7);
  EXPECT_EQ(c.rattler_threshold, 4);
  EXPECT_EQ(c.rattlers, 2);
  EXPECT_EQ(c.particles_no_rattlers, 5);
  EXPECT_EQ(c.contacts_no_rattlers, 10);
  EXPECT_DOUBLE_EQ(*c.z_no_rattlers, 4.0);
}

TEST(Coordination, RattlerThresholdIsTwoWhenFrictional) {
  const Packing p = testing::graph_packing(8, cascade_edges(), 0.5);
  const CoordinationResult c = measure_coordination(p, true);
  EXPECT_EQ(c.rattler_threshold, 2);
  EXPECT_EQ(c.rattlers, 1);  // only 6; 5 keeps 3 contacts
  EXPECT_EQ(c.particles_no_rattlers, 6);
  EXPECT_EQ(c.contacts_no_rattlers, 13);
}

TEST(Coordination, WithoutRattlerRemovalOnlyPlainZ) {
  const Packing p = testing::graph_packing(8, cascade_edges(), 0.0);
  const nlohmann::json j = to_json(measure_coordination(p, false));
  EXPECT_FALSE(j.contains("z_no_rattlers"));
  EXPECT_DOUBLE_EQ(j["z"].get<double>(), 4.0);
}

TEST(Coordination, NoContactsGivesNullZ) {
  const Packing p = testing::graph_packing(3, {}, 0.0);
  const nlohmann::json j = to_json(measure_coordination(p, true));
  EXPECT_TRUE(j["z"].is_null());
  EXPECT_TRUE(j["z_no_rattlers"].is_null());
  EXPECT_EQ(j["floater_fraction"].get<double>(), 1.0);
}

TEST(ContactNumbers, HistogramAndGaussianExcludeFloaters) {
  const Packing p = testing::graph_packing(8, cascade_edges(), 0.0);
  // z: 0..2 -> 5, 3..4 -> 4, 5 -> 4, 6 -> 1, 7 -> 0
  const ContactNumberDistribution d = measure_contact_numbers(p);
  EXPECT_EQ(d.counts, (std::vector<std::int64_t>{1, 1, 0, 0, 3, 3}));
  EXPECT_EQ(d.edges.front(), -0.5);
  EXPECT_EQ(d.edges.back(), 5.5);
  EXPECT_DOUBLE_EQ(d.values[4], 3.0 / 8);
  ASSERT_TRUE(d.fit.has_value());
  EXPECT_EQ(d.fit->samples, 7);
  EXPECT_DOUBLE_EQ(d.fit->mean, 28.0 / 7);
  // deviations: -3, 0, 0, 0, 1, 1, 1 -> sum of squares 12, variance 12 / 6 = 2
  EXPECT_DOUBLE_EQ(d.fit->sd, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(d.fit->mean_error, std::sqrt(2.0) / std::sqrt(7.0));
}

}  // namespace
}  // namespace jamlab::measure
