// pow_positive against std::pow over sixty decades and the exponents the laws use, and at the
// points where its argument reduction switches branch.
#include "core/fast_pow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/random_stream.hpp"

namespace jamlab {
namespace {

double relative_error(double x, double a) {
  const double exact = std::pow(x, a);
  return std::abs(pow_positive(x, a) - exact) / exact;
}

TEST(FastPow, MatchesStdPowToAFewUlps) {
  RandomStream rng(3);
  for (double a : {0.28, 1.28, 0.5, 1.5, -0.3, 2.5}) {
    double worst = 0;
    for (int t = 0; t < 200000; ++t)
      worst = std::max(worst, relative_error(std::exp(140 * (rng.uniform() - 0.5)), a));
    EXPECT_LT(worst, 1e-15) << "a = " << a;
  }
}

TEST(FastPow, BranchPointsAndExactCases) {
  for (double x : {1.0, 2.0, 0.5, std::numbers::sqrt2, std::nextafter(std::numbers::sqrt2, 2.0),
                   std::nextafter(std::numbers::sqrt2, 0.0), 1e-300, 1e300, 3.0})
    EXPECT_LT(relative_error(x, 0.28), 1e-15) << "x = " << x;
  EXPECT_EQ(pow_positive(1.0, 0.28), 1.0);
  EXPECT_NEAR(pow_positive(16.0, 0.25), 2.0, 4e-16);
}

}  // namespace
}  // namespace jamlab
