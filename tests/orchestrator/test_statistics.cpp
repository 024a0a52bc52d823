// The estimators behind phi_c's error bars: seed averages, the jamming window, bootstrap
// intervals, the pooled fit and the fit verdict, against closed forms and planted answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "logic/fit_bootstrap.hpp"
#include "logic/fit_quality.hpp"
#include "logic/jamming_probability.hpp"
#include "logic/pooled_fit.hpp"
#include "logic/seed_statistics.hpp"

namespace jamlab::orch {
namespace {

TEST(SeedStatistics, StudentTQuantilesMatchTables) {
  // Two-sided 95 % points from any t table, and the one-sigma points used for 68 %.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706, 2e-3);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.303, 1e-3);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228, 1e-3);
  // Two degrees of freedom have a closed form: F(t) = 1/2 + t / (2 sqrt(2 + t^2)).
  const double q = 2 * 0.841344746 - 1;
  EXPECT_NEAR(student_t_quantile(0.841344746, 2), std::sqrt(2 * q * q / (1 - q * q)), 1e-6);
  EXPECT_NEAR(student_t_quantile(0.841344746, 1000), 1.0, 2e-3);
  EXPECT_NEAR(student_t_quantile(0.025, 10), -2.228, 1e-3);
}

TEST(SeedStatistics, MeanSpreadAndInterval) {
  SeedSummary s = summarize_seeds({0.60, 0.61, 0.62});
  EXPECT_EQ(s.n, 3);
  EXPECT_NEAR(s.mean, 0.61, 1e-12);
  EXPECT_NEAR(s.sd, 0.01, 1e-12);
  EXPECT_NEAR(s.se, 0.01 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.ci68, student_t_quantile(0.841344746, 2) * s.se, 1e-12);
  SeedSummary one = summarize_seeds({0.6});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.se, 0);  // one seed says nothing about the spread
}

TEST(JammingWindow, RecoversAPlantedProbit) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> u(0.60, 0.66);
  const double mu = 0.63, w = 0.005;
  std::vector<LabelledProbe> probes;
  for (int i = 0; i < 4000; ++i) {
    double phi = u(rng);
    probes.push_back({phi, phi - mu + w * noise(rng) > 0, i % 40});
  }
  JammingWindow r = fit_jamming_window(probes, 1e-4);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_FALSE(r.unresolved);
  EXPECT_NEAR(r.phi_half, mu, 4 * r.phi_half_se);
  EXPECT_LT(r.phi_half_se, 1e-3);
  EXPECT_NEAR(r.width, 2 * w, 0.15 * 2 * w);
  EXPECT_EQ(r.clusters, 40);
}

TEST(JammingWindow, SeparableProbesGiveTheGapAndAnUpperBound) {
  std::vector<LabelledProbe> probes = {
      {0.60, false, 1}, {0.62, false, 1}, {0.625, false, 2}, {0.63, true, 1}, {0.70, true, 2}};
  JammingWindow r = fit_jamming_window(probes, 0.002);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.unresolved);
  EXPECT_NEAR(r.phi_half, 0.6275, 1e-9);
  EXPECT_NEAR(r.width, 0.002, 1e-9);
  EXPECT_NEAR(r.phi_half_se, 0.005 / std::sqrt(12.0), 1e-4);
}

TEST(JammingWindow, AllOneAnswerIsRefused) {
  JammingWindow r = fit_jamming_window({{0.6, true, 1}, {0.7, true, 1}}, 0.002);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("unjammed"), std::string::npos);
}

ScalingFit fit_of(double phi_c, double phi_c_se, double z_c, double z_c_se, double alpha,
                  double alpha_se, double beta = 0.5, double beta_se = 0.05) {
  ScalingFit f;
  f.ok = true;
  f.phi_c = phi_c, f.phi_c_se = phi_c_se, f.z_c = z_c, f.z_c_se = z_c_se;
  f.alpha = alpha, f.alpha_se = alpha_se, f.beta = beta, f.beta_se = beta_se;
  return f;
}

TEST(FitQuality, ConsistentFitsPass) {
  auto q = assess_fits(fit_of(0.6401, 1e-4, 6.0, 0.05, 1.3, 0.05),
                       fit_of(0.64, 0, 6.02, 0.05, 1.32, 0.05), 0.639, 0.641, false);
  EXPECT_FALSE(q.ill_conditioned) << q.causes;
  EXPECT_TRUE(q.causes.empty());
}

TEST(FitQuality, EachCauseIsNamed) {
  auto fixed = fit_of(0.64, 0, 6.0, 0.05, 1.3, 0.05);
  auto bound = assess_fits(fit_of(0.639, 0, 6.0, 0.05, 1.3, 0.05), fixed, 0.639, 0.641, true);
  EXPECT_TRUE(bound.ill_conditioned);
  EXPECT_NE(bound.causes.find("on its bound"), std::string::npos) << bound.causes;

  auto outside = assess_fits(fit_of(0.630, 1e-3, 6.0, 0.05, 1.3, 0.05), fixed, 0.639, 0.641, false);
  EXPECT_NE(outside.causes.find("outside the bracket"), std::string::npos) << outside.causes;

  // The paper-style failure of issue 18: Z_c = 2.50 +- 1.3 against 4.21 +- 0.05.
  auto fixed_bad = fit_of(0.64, 0, 2.50, 1.3, 1.3, 0.05);
  auto big = assess_fits(fit_of(0.6401, 1e-4, 4.21, 0.05, 1.3, 0.05),
                         fit_of(0.64, 0, 0.5, 1.3, 1.3, 0.05), 0.639, 0.641, false);
  EXPECT_NE(big.causes.find("fixed fit: Z_c"), std::string::npos) << big.causes;
  EXPECT_NE(big.causes.find("error exceeds value"), std::string::npos);

  auto disagree = assess_fits(fit_of(0.6401, 1e-4, 4.34, 0.05, 1.3, 0.05),
                              fit_of(0.64, 0, 3.76, 0.1, 1.3, 0.05), 0.639, 0.641, false);
  EXPECT_NE(disagree.causes.find("Z_c: free 4.34 and fixed 3.76"), std::string::npos)
      << disagree.causes;
  (void)fixed_bad;
}

// Consistent fits that rest on packings cut off by relax.max_steps are not to be quoted: the
// verdict names how many points, and which bracket end, the cap decided.
TEST(FitQuality, PackingsCutOffByTheCapAreNamed) {
  const auto free = fit_of(0.6401, 1e-4, 6.0, 0.05, 1.3, 0.05);
  const auto fixed = fit_of(0.64, 0, 6.02, 0.05, 1.32, 0.05);
  EXPECT_FALSE(assess_fits(free, fixed, 0.639, 0.641, false, Unsettled{}).ill_conditioned);
  const auto points = assess_fits(free, fixed, 0.639, 0.641, false, Unsettled{3, 13, {}});
  EXPECT_TRUE(points.ill_conditioned);
  EXPECT_NE(points.causes.find("3 of 13 fit points stopped at relax.max_steps"), std::string::npos)
      << points.causes;
  EXPECT_EQ(points.causes.find("bracket"), std::string::npos) << points.causes;
  const auto ends = assess_fits(free, fixed, 0.639, 0.641, false, Unsettled{0, 13, {0.639, 0.641}});
  EXPECT_TRUE(ends.ill_conditioned);
  EXPECT_NE(ends.causes.find("bracket ends at phi = 0.63900, 0.64100"), std::string::npos)
      << ends.causes;
  EXPECT_EQ(ends.causes.find("fit points"), std::string::npos) << ends.causes;
}

std::vector<ScalingPoint> power_law_points(double phi_c, double alpha, double noise,
                                           std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  std::vector<ScalingPoint> pts;
  for (double d : {0.002, 0.004, 0.008, 0.015, 0.025, 0.04, 0.05, 0.003, 0.006, 0.012}) {
    double p = 1e4 * std::pow(d, alpha) * std::exp(noise * n(rng));
    double z = 6 + 8 * std::sqrt(d) + 0.5 * noise * n(rng);
    pts.push_back({phi_c + d, p, z});
  }
  return pts;
}

TEST(FitBootstrap, IntervalIsReproducibleAndShrinksWithTheNoise) {
  std::mt19937_64 rng(5);
  ScalingFitter fixed = [](const std::vector<ScalingPoint>& p) {
    return fit_scaling(p, 0.64, 0.64);
  };
  auto noisy = power_law_points(0.64, 1.28, 0.2, rng);
  auto quiet = power_law_points(0.64, 1.28, 0.02, rng);
  BootstrapFit a = bootstrap_fit({noisy}, fixed, 200, 11);
  BootstrapFit b = bootstrap_fit({noisy}, fixed, 200, 11);
  BootstrapFit c = bootstrap_fit({quiet}, fixed, 200, 11);
  EXPECT_EQ(a.alpha.lo, b.alpha.lo);
  EXPECT_EQ(a.alpha.hi, b.alpha.hi);
  EXPECT_GT(a.replicates, 150);
  EXPECT_LT(a.alpha.lo, a.alpha.hi);
  EXPECT_LT(c.alpha.hi - c.alpha.lo, 0.3 * (a.alpha.hi - a.alpha.lo));
  EXPECT_LT(c.alpha.lo, 1.28 + 0.05);
  EXPECT_GT(c.alpha.hi, 1.28 - 0.05);
}

// Seeds that jam at different phi_c but follow one law: shifted to the mean, they are one curve,
// and both pooled forms recover the law and agree.
TEST(PooledFit, SeedsShiftedToTheirMeanRecoverThePlantedLaw) {
  std::mt19937_64 rng(7);
  std::vector<SeedPackings> seeds;
  for (double pc : {0.597, 0.600, 0.603})
    seeds.push_back({pc, pc - 0.0005, pc + 0.0005, power_law_points(pc, 1.25, 0.02, rng)});
  const auto p = fit_pooled(seeds, 0.600);
  ASSERT_TRUE(p);
  ASSERT_EQ(p->groups.size(), 3u);
  EXPECT_NEAR(p->groups[0][0].phi - seeds[0].points[0].phi, 0.003, 1e-12);
  EXPECT_NEAR(p->lo, 0.5995, 1e-12);
  EXPECT_NEAR(p->hi, 0.6005, 1e-12);
  ASSERT_TRUE(p->fixed.ok) << p->fixed.message;
  ASSERT_TRUE(p->free.ok) << p->free.message;
  EXPECT_FALSE(p->free_on_bound);
  EXPECT_NEAR(p->free.phi_c, 0.600, 3e-4);
  EXPECT_NEAR(p->fixed.z_c, 6.0, 0.05);
  EXPECT_NEAR(p->free.z_c, 6.0, 0.1);
  EXPECT_NEAR(p->fixed.alpha, 1.25, 0.03);
  EXPECT_NEAR(p->free.alpha, 1.25, 0.06);
  EXPECT_EQ(p->fixed.n, 3 * static_cast<int>(seeds[0].points.size()));
  EXPECT_FALSE(p->quality.ill_conditioned) << p->quality.causes;
}

// Packings whose law starts 0.01 below every bracket: the free optimum lies under the common
// bracket, is held on its bound, and the pooled fit is flagged with that cause named.
TEST(PooledFit, APhiCBelowTheSeedsBracketsIsHeldOnTheBoundAndFlagged) {
  std::mt19937_64 rng(8);
  std::vector<SeedPackings> seeds;
  for (double pc : {0.598, 0.602})
    seeds.push_back({pc, pc - 0.0005, pc + 0.0005, power_law_points(pc - 0.01, 1.25, 0.02, rng)});
  for (auto& s : seeds)  // only the packings above the bracket were made
    std::erase_if(s.points, [&](const ScalingPoint& q) { return q.phi <= s.hi; });
  const auto p = fit_pooled(seeds, 0.600);
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->free.ok) << p->free.message;
  EXPECT_TRUE(p->free_on_bound);
  EXPECT_EQ(p->free.phi_c, p->lo);
  EXPECT_TRUE(p->quality.ill_conditioned);
  EXPECT_NE(p->quality.causes.find("held on its bound"), std::string::npos) << p->quality.causes;
}

TEST(PooledFit, NoPackingsNoFit) {
  EXPECT_FALSE(fit_pooled({{0.6, 0.599, 0.601, {}}}, 0.6));
}

}  // namespace
}  // namespace jamlab::orch
