#include <gtest/gtest.h>

#include <cmath>

#include "logic/bisection.hpp"

namespace jamlab::orch {
namespace {

// Drives the pure functions with a threshold physics: jammed iff phi > phi_c.
BisectionState drive(const BisectionParams& p, double phi_c, std::vector<Probe>* seen = nullptr,
                     int* rounds = nullptr) {
  RoundOutcome out = start_bisection(p);
  std::vector<Probe> all;
  int n = 0;
  while (!out.next_round.empty()) {
    std::vector<Probe> round;
    for (double phi : out.next_round) round.push_back({phi, phi > phi_c});
    out = apply_round(p, out.state, round, all);
    all.insert(all.end(), round.begin(), round.end());
    ++n;
  }
  if (seen) *seen = all;
  if (rounds) *rounds = n;
  return out.state;
}

TEST(Bisection, VerifiesTheBracketFirst) {
  BisectionParams p{0.55, 0.70, 0.01, 20, 1, true};
  RoundOutcome out = start_bisection(p);
  EXPECT_EQ(out.next_round, (std::vector<double>{0.55, 0.70}));
  EXPECT_EQ(out.state.probes, 2);
}

TEST(Bisection, HalvesTheBracket) {
  BisectionParams p{0.5, 0.7, 1e-9, 20, 1, false};
  RoundOutcome out = start_bisection(p);
  ASSERT_EQ(out.next_round.size(), 1u);
  EXPECT_DOUBLE_EQ(out.next_round[0], 0.6);
  out = apply_round(p, out.state, {{0.6, true}}, {});
  EXPECT_DOUBLE_EQ(out.state.lo, 0.5);
  EXPECT_DOUBLE_EQ(out.state.hi, 0.6);
  EXPECT_DOUBLE_EQ(out.next_round.at(0), 0.55);
  out = apply_round(p, out.state, {{0.55, false}}, {{0.6, true}});
  EXPECT_DOUBLE_EQ(out.state.lo, 0.55);
  EXPECT_DOUBLE_EQ(out.state.hi, 0.6);
  EXPECT_DOUBLE_EQ(out.next_round.at(0), 0.575);
}

TEST(Bisection, StopsAtTolerance) {
  BisectionParams p{0.55, 0.70, 0.005, 50, 1, true};
  int rounds = 0;
  auto s = drive(p, 0.6412, nullptr, &rounds);
  EXPECT_EQ(s.status, "converged");
  EXPECT_LE(s.hi - s.lo, 0.005 * (1 + 1e-9));
  EXPECT_GT(s.hi - s.lo, 0.0025);  // stopped as soon as it could
  EXPECT_LT(s.lo, 0.6412);
  EXPECT_GT(s.hi, 0.6412);
  ASSERT_TRUE(s.phi_c);
  EXPECT_NEAR(*s.phi_c, 0.6412, 0.0025);
  EXPECT_EQ(s.probes, 2 + 5);  // 0.15 / 2^5 < 0.005
  EXPECT_EQ(rounds, 6);
  EXPECT_EQ(s.anomalies, 0);
}

TEST(Bisection, MaxProbesEndsExhaustedWithTheBracket) {
  BisectionParams p{0.55, 0.70, 1e-6, 5, 1, true};
  auto s = drive(p, 0.6412);
  EXPECT_EQ(s.status, "exhausted");
  EXPECT_EQ(s.probes, 5);
  ASSERT_TRUE(s.phi_c);
  EXPECT_LT(s.lo, 0.6412);
  EXPECT_GT(s.hi, 0.6412);
  EXPECT_NE(s.message.find("max_probes"), std::string::npos);
}

TEST(Bisection, SeveralProbesPerRound) {
  BisectionParams p{0.55, 0.70, 0.002, 50, 3, false};
  int rounds = 0;
  auto s = drive(p, 0.6412, nullptr, &rounds);
  EXPECT_EQ(s.status, "converged");
  EXPECT_LT(s.lo, 0.6412);
  EXPECT_GT(s.hi, 0.6412);
  EXPECT_EQ(rounds, 4);  // the bracket shrinks 4x per round: 0.15 -> 0.0375 -> ... -> 0.0006
}

TEST(Bisection, PhiCBelowTheBracket) {
  BisectionParams p{0.55, 0.70, 0.01, 20, 1, true};
  auto s = drive(p, 0.50);
  EXPECT_EQ(s.status, "no_bracket");
  EXPECT_FALSE(s.phi_c);
  EXPECT_NE(s.message.find("below"), std::string::npos);
}

TEST(Bisection, PhiCAboveTheBracket) {
  BisectionParams p{0.55, 0.70, 0.01, 20, 1, true};
  auto s = drive(p, 0.75);
  EXPECT_EQ(s.status, "no_bracket");
  EXPECT_NE(s.message.find("above"), std::string::npos);
}

TEST(Bisection, InvertedBracketIsAnAnomaly) {
  BisectionParams p{0.55, 0.70, 0.01, 20, 1, true};
  RoundOutcome out = start_bisection(p);
  out = apply_round(p, out.state, {{0.55, true}, {0.70, false}}, {});
  EXPECT_EQ(out.state.status, "no_bracket");
  EXPECT_EQ(out.state.anomalies, 1);
  EXPECT_EQ(out.anomalous.size(), 2u);
}

TEST(Bisection, FindAnomalies) {
  std::vector<Probe> ok = {{0.6, false}, {0.62, false}, {0.64, true}, {0.66, true}};
  EXPECT_TRUE(find_anomalies(ok).empty());
  std::vector<Probe> bad = {{0.6, false}, {0.62, true}, {0.64, false}, {0.66, true}};
  auto a = find_anomalies(bad);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], (std::pair<std::size_t, std::size_t>{1, 2}));
  std::vector<Probe> failed = {{0.62, true}, {0.64, std::nullopt}};
  EXPECT_TRUE(find_anomalies(failed).empty());
}

TEST(Bisection, NonMonotoneRoundIsRecordedNotHidden) {
  // Jammed at 0.5875 but unjammed at 0.625: the bracket keeps the lowest jammed probe.
  BisectionParams p{0.55, 0.70, 0.001, 50, 3, false};
  RoundOutcome out = start_bisection(p);
  ASSERT_EQ(out.next_round.size(), 3u);
  std::vector<Probe> round = {
      {out.next_round[0], true}, {out.next_round[1], false}, {out.next_round[2], true}};
  out = apply_round(p, out.state, round, {});
  EXPECT_EQ(out.state.anomalies, 1);
  EXPECT_EQ(out.anomalous, (std::vector<std::size_t>{0, 1}));
  EXPECT_DOUBLE_EQ(out.state.hi, round[0].phi);
  EXPECT_EQ(out.state.status, "running");
}

TEST(Bisection, AnomalyAgainstAnEarlierRound) {
  BisectionParams p{0.5, 0.7, 1e-6, 50, 1, false};
  BisectionState s;
  s.lo = 0.6;
  s.hi = 0.7;
  s.round = 1;
  s.probes = 1;
  // Earlier: unjammed at 0.6. Now jammed at 0.65 is fine; flag a jammed probe at 0.55 fed in
  // from elsewhere (a re-probe) against it.
  auto out = apply_round(p, s, {{0.55, true}}, {{0.6, false}});
  EXPECT_EQ(out.state.anomalies, 1);
}

TEST(Bisection, AllProbesFailed) {
  BisectionParams p{0.5, 0.7, 0.01, 20, 1, false};
  auto out = start_bisection(p);
  out = apply_round(p, out.state, {{0.6, std::nullopt}}, {});
  EXPECT_EQ(out.state.status, "failed");
  EXPECT_TRUE(out.next_round.empty());
}

TEST(Bisection, ProbesAreRoundedForReadableSpecs) {
  auto v = interior_points(0.55, 0.70, 1);
  EXPECT_EQ(v[0], 0.625);
  EXPECT_EQ(round_phi(0.1 + 0.2), 0.3);
}

}  // namespace
}  // namespace jamlab::orch
