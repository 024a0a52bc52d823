#include "measure/radial_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lattices.hpp"

namespace jamlab::measure {
namespace {

std::int64_t pairs_near(const RadialDistribution& g, double r) {
  const auto k = static_cast<std::size_t>(r / g.dr);
  std::int64_t sum = 0;
  for (std::size_t b = k > 0 ? k - 1 : 0; b <= k + 1 && b < g.counts.size(); ++b) {
    sum += g.counts[b];
  }
  return sum;
}

TEST(RadialDistribution, FccPeaksAtLatticeShells) {
  const double a = 1e-3;
  const Packing p = testing::fcc(6, a, 1e-7, 1.0);  // N = 864, L = 6a
  const auto g = measure_rdf(p, 5.0, 0.01);
  ASSERT_TRUE(g.has_value());
  const double r1 = a / std::sqrt(2.0);
  EXPECT_NEAR(g->mean_diameter, r1 + 2e-7, 1e-15);
  EXPECT_LE(g->rmax, p.box / 2);
  EXPECT_NEAR(g->r0, r1, g->dr);
  EXPECT_GT(g->peak_height, 10.0);
  // Each particle has 12 neighbours at r1 and 6 at a: 6 N and 3 N pairs.
  EXPECT_EQ(pairs_near(*g, r1), 6 * 864);
  EXPECT_EQ(pairs_near(*g, a), 3 * 864);
  EXPECT_EQ(pairs_near(*g, std::sqrt(1.5) * a), 12 * 864);
  // Nothing between the first two shells.
  EXPECT_EQ(pairs_near(*g, 0.85 * a), 0);
  ASSERT_TRUE(g->g_2r0.has_value());  // 2 r0 = sqrt(2) a < L / 2
}

TEST(RadialDistribution, SimpleCubicPeaksAtSpacing) {
  const double a = 2e-3;
  const Packing p = testing::simple_cubic(8, a, 1e-7, 1.0);  // N = 512, L = 8a
  const auto g = measure_rdf(p, 3.0, 0.01);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->r0, a, g->dr);
  EXPECT_EQ(pairs_near(*g, a), 3 * 512);
  EXPECT_EQ(pairs_near(*g, std::sqrt(2.0) * a), 6 * 512);
  EXPECT_EQ(pairs_near(*g, std::sqrt(3.0) * a), 4 * 512);
  EXPECT_EQ(pairs_near(*g, 2 * a), 3 * 512);
}

// Uniform random points: g ~ 1 everywhere; and the cell list must count exactly the pairs
// a direct O(N^2) loop counts.
TEST(RadialDistribution, IdealGasTendsToOneAndCellListIsExact) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Packing p;
  p.box = 1;
  for (int i = 0; i < 4000; ++i) {
    p.position.push_back({u(rng), u(rng), u(rng)});
    p.radius.push_back(0.01);
  }
  const auto g = measure_rdf(p, 10.0, 0.5);  // rmax 0.2, dr 0.01: 5 cells a side
  ASSERT_TRUE(g.has_value());
  std::int64_t in_range = 0;
  double mean_g = 0;
  for (std::size_t k = 0; k < g->counts.size(); ++k) {
    in_range += g->counts[k];
    if (k >= 5) mean_g += g->values[k];
  }
  mean_g /= static_cast<double>(g->counts.size() - 5);
  EXPECT_NEAR(mean_g, 1.0, 0.02);
  std::int64_t direct = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double r2 = 0;
      for (int a = 0; a < 3; ++a) {
        double d = p.position[i][a] - p.position[j][a];
        d -= std::nearbyint(d);
        r2 += d * d;
      }
      direct += r2 < g->rmax * g->rmax;
    }
  }
  EXPECT_EQ(in_range, direct);
}

TEST(RadialDistribution, RangeClippedToHalfBox) {
  const Packing p = testing::simple_cubic(4, 1e-3, 1e-7, 1.0);
  const auto g = measure_rdf(p, 100.0, 0.05);
  ASSERT_TRUE(g.has_value());
  EXPECT_LE(g->rmax, p.box / 2);
  EXPECT_GT(g->rmax, p.box / 2 - g->dr);
  EXPECT_EQ(g->edges.size(), g->values.size() + 1);
}

}  // namespace
}  // namespace jamlab::measure
