#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "logic/power_law_fit.hpp"

namespace jamlab::orch {
namespace {

struct Truth {
  double phi_c = 0.645, a = 3.0e4, alpha = 1.25, z_c = 6.0, b = 7.0, beta = 0.5;
};

std::vector<ScalingPoint> synthetic(const Truth& t, double noise_p, double noise_z, unsigned seed,
                                    int n = 12) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<ScalingPoint> pts;
  for (int i = 0; i < n; ++i) {
    double d = std::exp(std::log(1e-3) + (std::log(1e-1) - std::log(1e-3)) * i / (n - 1));
    double p = t.a * std::pow(d, t.alpha) * std::exp(noise_p * g(rng));
    double z = t.z_c + t.b * std::pow(d, t.beta) + noise_z * g(rng);
    pts.push_back({t.phi_c + d, p, z});
  }
  return pts;
}

TEST(PowerLawFit, ExactDataGivesExactParameters) {
  Truth t;
  auto f = fit_scaling(synthetic(t, 0, 0, 1), std::nullopt, 0.64);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.phi_c, t.phi_c, 1e-6);
  EXPECT_NEAR(f.alpha, t.alpha, 1e-4);
  EXPECT_NEAR(f.beta, t.beta, 1e-4);
  EXPECT_NEAR(f.z_c, t.z_c, 1e-4);
  EXPECT_NEAR(f.a / t.a, 1.0, 1e-3);
}

// Over many noise draws the truth lies within 3 standard errors, and the errors are not
// absurdly large either.
TEST(PowerLawFit, NoisyDataRecoverTruthWithinErrorBarsPhiCFree) {
  Truth t;
  int inside = 0, trials = 20;
  for (int k = 0; k < trials; ++k) {
    auto f = fit_scaling(synthetic(t, 0.03, 0.02, 100 + k), std::nullopt, 0.644);
    ASSERT_TRUE(f.ok) << f.message;
    bool ok = std::fabs(f.phi_c - t.phi_c) < 3 * f.phi_c_se &&
              std::fabs(f.alpha - t.alpha) < 3 * f.alpha_se &&
              std::fabs(f.beta - t.beta) < 3 * f.beta_se && std::fabs(f.z_c - t.z_c) < 3 * f.z_c_se;
    inside += ok;
    EXPECT_LT(f.alpha_se, 0.2);
    EXPECT_LT(f.phi_c_se, 2e-3);
    EXPECT_GT(f.alpha_se, 0);
  }
  EXPECT_GE(inside, trials - 2);
}

TEST(PowerLawFit, NoisyDataWithPhiCFixed) {
  Truth t;
  int inside = 0, trials = 20;
  for (int k = 0; k < trials; ++k) {
    auto f = fit_scaling(synthetic(t, 0.03, 0.02, 500 + k), t.phi_c, t.phi_c);
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_EQ(f.phi_c, t.phi_c);
    EXPECT_EQ(f.phi_c_se, 0);
    inside += std::fabs(f.alpha - t.alpha) < 3 * f.alpha_se &&
              std::fabs(f.beta - t.beta) < 3 * f.beta_se && std::fabs(f.z_c - t.z_c) < 3 * f.z_c_se;
  }
  EXPECT_GE(inside, trials - 2);
}

TEST(PowerLawFit, GranularExponents) {
  Truth t;
  t.phi_c = 0.581;
  t.alpha = 1.48;
  t.z_c = 4.53;
  t.beta = 0.46;
  auto f = fit_scaling(synthetic(t, 0.02, 0.01, 9), std::nullopt, 0.5805);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.alpha, 1.48, 4 * f.alpha_se);
  EXPECT_NEAR(f.z_c, 4.53, 4 * f.z_c_se);
}

TEST(PowerLawFit, TooFewPoints) {
  Truth t;
  auto f = fit_scaling(synthetic(t, 0, 0, 1, 3), std::nullopt, 0.64);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("need at least"), std::string::npos);
}

TEST(PowerLawFit, IgnoresUnjammedPoints) {
  Truth t;
  auto pts = synthetic(t, 0, 0, 1);
  pts.push_back({0.60, 0.0, 2.0});  // zero pressure: below phi_c
  auto f = fit_scaling(pts, std::nullopt, 0.64);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.n, 12);
  EXPECT_NEAR(f.alpha, t.alpha, 1e-3);
}

TEST(PowerLawFit, StartsBelowTheDataWhenTheGuessIsAbove) {
  Truth t;
  auto f = fit_scaling(synthetic(t, 0, 0, 1), std::nullopt, 0.7);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.phi_c, t.phi_c, 1e-5);
}

// Data whose phi_c (0.645) lies below the bound: the fit is held at the bound and says so;
// with the bound below the truth it is the plain free fit.
TEST(PowerLawFit, PhiCIsNeverBelowTheHighestUnjammedProbe) {
  Truth t;
  const auto pts = synthetic(t, 0.01, 0.01, 3);
  const ScalingFit held = fit_scaling_above(pts, 0.6452, 0.646);
  ASSERT_TRUE(held.ok) << held.message;
  EXPECT_EQ(held.phi_c, 0.6452);
  EXPECT_EQ(held.phi_c_se, 0);
  EXPECT_NE(held.message.find("held at the highest unjammed probe"), std::string::npos);
  const ScalingFit free = fit_scaling_above(pts, 0.64, 0.646);
  const ScalingFit plain = fit_scaling(pts, std::nullopt, 0.646);
  ASSERT_TRUE(free.ok && plain.ok);
  EXPECT_EQ(free.phi_c, plain.phi_c);
  EXPECT_TRUE(free.message.empty());
  EXPECT_LT(free.phi_c, 0.6452);  // so the first case really was constrained
}

}  // namespace
}  // namespace jamlab::orch
