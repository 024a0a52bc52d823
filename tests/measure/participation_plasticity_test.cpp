#include <gtest/gtest.h>

#include <cmath>

#include "lattices.hpp"
#include "measure/participation.hpp"
#include "measure/plasticity.hpp"

namespace jamlab::measure {
namespace {

TEST(Participation, EqualForcesGiveOne) {
  const Packing p = testing::fcc(3, 1e-3, 1e-6, 0.4);
  const ParticipationResult r = measure_participation(p);
  EXPECT_EQ(r.contacts, static_cast<std::int64_t>(p.contacts.size()));
  EXPECT_NEAR(*r.gamma, 1.0, 1e-12);
}

TEST(Participation, SingleForceGivesOneOverM) {
  Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 0.0);
  p.contacts[5].fn = {0, 0, 2.0};
  p.contacts[5].ft = {0, 1.0, 0};
  const ParticipationResult r = measure_participation(p);
  EXPECT_DOUBLE_EQ(*r.gamma, 1.0 / p.contacts.size());
}

TEST(Participation, AllZeroForcesGiveNull) {
  const Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 0.0);
  EXPECT_TRUE(to_json(measure_participation(p))["gamma"].is_null());
}

// mu = 0.5, |fn| = 1 (or 0 for the last), ft chosen for the Sigma in the comment.
Packing plasticity_case() {
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {2, 3}, {3, 4},
                                                  {4, 5}, {5, 0}, {0, 3}};
  Packing p = testing::graph_packing(6, edges, 0.5);
  p.contacts[0].ft = {0, 0, 0};                   // Sigma 0
  p.contacts[1].ft = {0, 0.25, 0};                // 0.5
  p.contacts[2].ft = {0, 0.5, 0};                 // exactly 1: sliding
  p.contacts[3].ft = {0, 0, 0.5 * (1 - 1e-7)};    // within 1e-6 of 1: sliding
  p.contacts[4].ft = {0, 0.3, 0.4 * (1 - 2e-5)};  // just below 1 - 1e-5: elastic
  p.contacts[5].ft = {0, 0.3, 0.4};               // 0.3-0.4-0.5 triangle: Sigma = 1 up to rounding
  p.contacts[6].fn = {0, 0, 0};                   // undefined, left out
  p.contacts[6].ft = {0, 0.1, 0};
  return p;
}

TEST(Plasticity, SigmaAtMostOneAndSlidingCounted) {
  const Packing p = plasticity_case();
  const auto sigma = plasticity_indices(p);
  ASSERT_EQ(sigma.size(), 7u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_LE(sigma[k], 1.0 + 1e-15) << "contact " << k;
  EXPECT_TRUE(std::isnan(sigma[6]));
  EXPECT_DOUBLE_EQ(sigma[1], 0.5);
  EXPECT_EQ(sigma[2], 1.0);

  const auto r = measure_plasticity(p, 10, 1e-6);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->contacts, 6);
  EXPECT_EQ(r->zero_normal, 1);
  EXPECT_EQ(r->sliding, 3);
  EXPECT_DOUBLE_EQ(r->sliding_fraction, 0.5);
  EXPECT_EQ(r->above_one, 0);
  // Every contact lands in the histogram, the sliding ones in the last bin.
  EXPECT_EQ(r->histogram.counts, (std::vector<std::int64_t>{1, 0, 0, 0, 0, 1, 0, 0, 0, 4}));
  double integral = 0;
  for (double v : r->histogram.values) integral += v * 0.1;
  EXPECT_NEAR(integral, 1.0, 1e-12);
}

TEST(Plasticity, UndefinedWithoutFiniteFriction) {
  Packing p = plasticity_case();
  p.friction = 0;
  EXPECT_FALSE(measure_plasticity(p, 10, 1e-6).has_value());
  p.friction = INFINITY;
  EXPECT_FALSE(measure_plasticity(p, 10, 1e-6).has_value());
}

}  // namespace
}  // namespace jamlab::measure
