#include "measure/force_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lattices.hpp"
#include "measure/gamma_law_fit.hpp"

namespace jamlab::measure {
namespace {

// P(f) = a f^lambda exp(-(1 + lambda) f) is the Gamma density of shape and rate 1 + lambda.
std::vector<double> draw_force_law(double lambda, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::gamma_distribution<double> law(1 + lambda, 1 / (1 + lambda));
  std::vector<double> f(n);
  for (double& x : f) x = law(rng);
  return f;
}

double integral(const Histogram& h) {
  double sum = 0;
  for (std::size_t k = 0; k < h.values.size(); ++k) {
    sum += h.values[k] * (h.edges[k + 1] - h.edges[k]);
  }
  return sum;
}

class GammaLawFitRecovers : public ::testing::TestWithParam<double> {};

TEST_P(GammaLawFitRecovers, LambdaWithinThreeSigma) {
  const double lambda = GetParam();
  // Scaled by an arbitrary force unit: the fit must not care.
  std::vector<double> f = draw_force_law(lambda, 20000, 20050101);
  for (double& x : f) x *= 3.7e-4;
  const auto fit = fit_gamma_law(f);
  ASSERT_TRUE(fit.has_value());
  EXPECT_EQ(fit->samples, 20000);
  EXPECT_LT(fit->lambda_error, 0.05);
  EXPECT_GT(fit->lambda_error, 0.0);
  EXPECT_LT(std::abs(fit->lambda - lambda), 3 * fit->lambda_error)
      << "fit " << fit->lambda << " +- " << fit->lambda_error;
  const double k = 1 + lambda;
  const double a = std::exp(k * std::log(k) - std::lgamma(k));
  EXPECT_LT(std::abs(fit->a - a), 3 * fit->a_error + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Lambdas, GammaLawFitRecovers, ::testing::Values(0.5, 2.0));

// Var(k) = k / (n (k trigamma(k) - 1)), with trigamma(k) = sum_m 1 / (k + m)^2 summed here
// directly (tail ~ 1 / (k + M)), independent of the library's special function.
TEST(GammaLawFit, StandardErrorMatchesFisherInformation) {
  const auto fit = fit_gamma_law(draw_force_law(0.0, 20000, 7));
  ASSERT_TRUE(fit.has_value());
  const double k = fit->lambda + 1;
  double trigamma = 0;
  const int terms = 1000000;
  for (int m = terms - 1; m >= 0; --m) trigamma += 1 / ((k + m) * (k + m));
  trigamma += 1 / (k + terms);
  EXPECT_NEAR(fit->lambda_error, std::sqrt(k / (20000 * (k * trigamma - 1))), 1e-9);
}

// The stated error must be honest: over many independent samples of 2000 forces, the spread
// of the fitted lambda matches the mean stated error, and the bias is within the noise.
TEST(GammaLawFit, StatedErrorMatchesSpreadOverRepeats) {
  const double lambda = 1.0;
  const int repeats = 400;
  double sum = 0, sum2 = 0, stated = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto fit = fit_gamma_law(draw_force_law(lambda, 2000, 1000 + r));
    ASSERT_TRUE(fit.has_value());
    sum += fit->lambda;
    sum2 += fit->lambda * fit->lambda;
    stated += fit->lambda_error;
  }
  const double mean = sum / repeats;
  const double spread = std::sqrt((sum2 - repeats * mean * mean) / (repeats - 1));
  stated /= repeats;
  EXPECT_NEAR(spread / stated, 1.0, 0.15);  // the sd of a 400-sample sd is ~3.5%
  EXPECT_LT(std::abs(mean - lambda), 4 * stated / std::sqrt(repeats) + 0.01);
}

TEST(GammaLawFit, UndefinedForEqualOrTooFewSamples) {
  EXPECT_FALSE(fit_gamma_law({2.0, 2.0, 2.0}).has_value());
  EXPECT_FALSE(fit_gamma_law({1.0}).has_value());
  EXPECT_FALSE(fit_gamma_law({0.0, 0.0}).has_value());
}

TEST(ForceDistribution, HistogramsIntegrateToOne) {
  std::vector<double> f = draw_force_law(0.5, 5000, 11);
  f.push_back(0.0);  // a zero force: in the linear bins, outside the log ones
  const auto d = force_distribution(f, ForceHistogramSettings{});
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->samples, 5001);
  EXPECT_EQ(d->zero_samples, 1);
  EXPECT_NEAR(integral(d->linear), 1.0, 1e-12);
  EXPECT_EQ(d->linear.below + d->linear.above, 0);
  EXPECT_NEAR(integral(d->log), 1.0 - 1.0 / 5001, 1e-12);
  EXPECT_EQ(d->log.below, 1);
  EXPECT_EQ(d->linear.counts.size(), 50u);
  EXPECT_EQ(d->log.counts.size(), 40u);
  // Mean of the normalised sample is 1 by construction.
  double mean = 0;
  for (double x : f) mean += x / d->mean;
  EXPECT_NEAR(mean / f.size(), 1.0, 1e-12);
}

TEST(ForceDistribution, FixedRangesCountOutliers) {
  ForceHistogramSettings s;
  s.linear_max = 2.0;
  s.linear_bins = 4;
  s.log_min = 0.5;
  s.log_max = 2.0;
  s.log_bins = 2;
  // Mean 1: the normalised samples are (up to rounding) the same numbers.
  const auto d = force_distribution({0.2, 0.6, 0.7, 2.5}, s);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->linear.counts, (std::vector<std::int64_t>{1, 2, 0, 0}));
  EXPECT_EQ(d->linear.above, 1);
  EXPECT_DOUBLE_EQ(d->linear.values[0], 1.0 / (4 * 0.5));
  EXPECT_EQ(d->log.edges, (std::vector<double>{0.5, 1.0, 2.0}));
  EXPECT_EQ(d->log.counts, (std::vector<std::int64_t>{2, 0}));
  EXPECT_EQ(d->log.below, 1);
  EXPECT_EQ(d->log.above, 1);
}

TEST(ForceDistribution, TangentialOnlyWhenFrictional) {
  Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 2.0);
  EXPECT_TRUE(measure_force_distributions(p, {}).normal.has_value());
  EXPECT_FALSE(measure_force_distributions(p, {}).tangential.has_value());
  for (auto& c : p.contacts) c.ft = {0, 0.1, 0};
  p.friction = 0.5;
  const auto d = measure_force_distributions(p, {});
  ASSERT_TRUE(d.tangential.has_value());
  EXPECT_NEAR(d.tangential->mean, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(d.normal->mean, 2.0);
  // equal forces: all in one bin, the fit undefined
  EXPECT_FALSE(d.normal->fit.has_value());
  EXPECT_NEAR(integral(d.normal->log), 1.0, 1e-12);
  EXPECT_TRUE(to_json(d)["normal"]["fit"].is_null());
}

TEST(ForceDistribution, UnsetWithoutContacts) {
  EXPECT_FALSE(force_distribution({}, {}).has_value());
  EXPECT_FALSE(force_distribution({0.0, 0.0}, {}).has_value());
}

}  // namespace
}  // namespace jamlab::measure
