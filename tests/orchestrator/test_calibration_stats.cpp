// Calibration of the stated error bars (issue 18, item 5): synthetic studies with a known
// phi_c, a known seed-to-seed spread and planted contradictions, run through the real
// bisection and the real estimators. Over 200 seeded trials a 68 % interval must hold the
// truth in 60 to 76 % of them (the binomial 2-sigma band is +-6.6 %), and every planted
// contradiction must be flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "logic/bisection.hpp"
#include "logic/fit_bootstrap.hpp"
#include "logic/jamming_probability.hpp"
#include "logic/seed_statistics.hpp"

namespace jamlab::orch {
namespace {

constexpr int kTrials = 200;
constexpr double kTruth = 0.64, kSeedSpread = 0.004;

// One seed's bisection against a packing that jams above its own threshold: the probes of
// one compression are monotone, and the thresholds scatter over seeds, so the fraction of
// seeds jammed at phi is Phi((phi - kTruth) / kSeedSpread).
std::vector<Probe> bisect(double threshold) {
  BisectionParams p{.lo = 0.60, .hi = 0.70, .tolerance = 0.001, .max_probes = 14};
  RoundOutcome o = start_bisection(p);
  std::vector<Probe> all;
  while (!o.next_round.empty()) {
    std::vector<Probe> round;
    for (double phi : o.next_round) round.push_back({phi, phi > threshold});
    RoundOutcome next = apply_round(p, o.state, round, all);
    all.insert(all.end(), round.begin(), round.end());
    o = next;
  }
  EXPECT_EQ(o.state.status, "converged");
  return all;
}

// The final bracket: the highest unjammed and the lowest jammed probe.
std::pair<double, double> bracket(const std::vector<Probe>& probes) {
  double lo = 0.60, hi = 0.70;
  for (const auto& p : probes) {
    if (*p.jammed)
      hi = std::min(hi, p.phi);
    else
      lo = std::max(lo, p.phi);
  }
  return {lo, hi};
}

struct Trial {
  std::vector<double> phi_c;          // per seed, the bisection's
  std::vector<LabelledProbe> probes;  // every probe of every seed
};

Trial synthetic(int seeds, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Trial t;
  for (int s = 0; s < seeds; ++s) {
    auto probes = bisect(kTruth + kSeedSpread * n(rng));
    for (const auto& p : probes) t.probes.push_back({p.phi, *p.jammed, s});
    const auto [lo, hi] = bracket(probes);
    t.phi_c.push_back(0.5 * (lo + hi));
  }
  return t;
}

TEST(Calibration, SeedMeanIntervalHoldsTheTruth) {
  for (int seeds : {3, 5}) {
    std::mt19937_64 rng(2005 + seeds);
    int hits = 0;
    for (int i = 0; i < kTrials; ++i) {
      SeedSummary s = summarize_seeds(synthetic(seeds, rng).phi_c);
      hits += std::fabs(s.mean - kTruth) <= s.ci68;
    }
    double coverage = static_cast<double>(hits) / kTrials;
    EXPECT_GE(coverage, 0.60) << seeds << " seeds";
    EXPECT_LE(coverage, 0.76) << seeds << " seeds";
    RecordProperty("seed_mean_coverage_" + std::to_string(seeds), std::to_string(coverage));
    std::printf("seed mean, %d seeds: 68 %% interval holds the truth in %.1f %% of %d trials\n",
                seeds, 100 * coverage, kTrials);
  }
}

TEST(Calibration, JammingWindowIntervalHoldsTheTruth) {
  for (int seeds : {3, 5}) {
    std::mt19937_64 rng(7 + seeds);
    int hits = 0, ok = 0;
    for (int i = 0; i < kTrials; ++i) {
      JammingWindow w = fit_jamming_window(synthetic(seeds, rng).probes, 0.001);
      if (!w.ok) continue;
      ++ok;
      hits += std::fabs(w.phi_half - kTruth) <= w.phi_half_ci68;
    }
    EXPECT_EQ(ok, kTrials);
    double coverage = static_cast<double>(hits) / kTrials;
    EXPECT_GE(coverage, 0.60) << seeds << " seeds";
    EXPECT_LE(coverage, 0.76) << seeds << " seeds";
    std::printf("phi_half, %d seeds: 68 %% interval holds the truth in %.1f %% of %d trials\n",
                seeds, 100 * coverage, kTrials);
  }
}

TEST(Calibration, EveryPlantedContradictionIsFlagged) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> gap(0.005, 0.03);
  int planted = 0, flagged = 0;
  for (int i = 0; i < kTrials; ++i) {
    std::normal_distribution<double> n(0, 1);
    double threshold = kTruth + kSeedSpread * n(rng);
    std::vector<Probe> packings = bisect(threshold);
    const auto [lo, hi] = bracket(packings);
    // An unjammed scaling packing above phi_c and a jammed one below it.
    std::size_t first = packings.size();
    packings.push_back({hi + gap(rng), false});
    packings.push_back({lo - gap(rng), true});
    planted += 2;
    std::vector<bool> hit(packings.size(), false);
    for (auto [j, u] : find_anomalies(packings)) hit[j] = hit[u] = true;
    flagged += hit[first] + hit[first + 1];
  }
  EXPECT_EQ(flagged, planted);
}

// The bootstrap's 68 % interval on alpha, from one history's scaling packings with a known
// exponent and log-normal pressure noise.
TEST(Calibration, BootstrapAlphaIntervalHoldsTheTruth) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0, 1);
  const double alpha = 1.28;
  ScalingFitter fixed = [](const std::vector<ScalingPoint>& p) {
    return fit_scaling(p, kTruth, kTruth);
  };
  int hits = 0, ok = 0;
  for (int i = 0; i < kTrials; ++i) {
    std::vector<ScalingPoint> pts;
    for (int k = 0; k < 16; ++k) {
      double d = 0.002 * std::pow(25.0, k / 15.0);
      pts.push_back({kTruth + d, 1e4 * std::pow(d, alpha) * std::exp(0.1 * n(rng)),
                     6 + 8 * std::sqrt(d) + 0.05 * n(rng)});
    }
    BootstrapFit b = bootstrap_fit({pts}, fixed, 200, i);
    if (b.replicates < 100) continue;
    ++ok;
    hits += b.alpha.lo <= alpha && alpha <= b.alpha.hi;
  }
  EXPECT_EQ(ok, kTrials);
  double coverage = static_cast<double>(hits) / kTrials;
  EXPECT_GE(coverage, 0.60);
  EXPECT_LE(coverage, 0.76);
  std::printf("bootstrap alpha: 68 %% interval holds the truth in %.1f %% of %d trials\n",
              100 * coverage, kTrials);
}

}  // namespace
}  // namespace jamlab::orch
