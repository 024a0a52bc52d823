// RelaxationMonitor's verdicts on synthetic pressure histories, against the rules it states.
#include "core/relaxation_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace jamlab {
namespace {

// A window of 20 steps samples every step: 21 samples span it.
RelaxSpec spec(bool stop_on_creep) {
  RelaxSpec s;
  s.window = 20;
  s.tolerance = 1e-3;
  s.max_steps = 1000;
  s.pressure_floor = 1e-6;
  s.kinetic_floor = 1e-20;
  s.stop_on_creep = stop_on_creep;
  return s;
}

// Feeds pressure p(step) with a large kinetic energy until a verdict; returns it and its step.
template <class Pressure, class Hypostatic>
std::pair<RelaxationMonitor::Verdict, long long> run(const RelaxSpec& s, Pressure p, Hypostatic h) {
  RelaxationMonitor m(s, 1);
  long long step = 0;
  const std::function<bool()> hypostatic = [&]() { return h(step); };
  for (;;) {
    ++step;
    const auto v = m.observe(p(step), 1.0, hypostatic);
    if (v != RelaxationMonitor::Verdict::kContinue) return {v, step};
  }
}

using V = RelaxationMonitor::Verdict;
const auto falling = [](long long step) { return 100 * std::exp(-0.01 * step); };
const auto always = [](long long) { return true; };

// relax.dt_after: once each step spans five of the first, the window and its samples stay
// spans of time. A window of 100 steps samples every 5; a held pressure fills it with its 21st
// sample, at step 105. After 50 steps of weight 1 (10 samples) every step of weight 5 is a
// sample, so the 21st comes 11 steps later.
TEST(RelaxationMonitor, AStepWeightKeepsTheWindowASpanOfTime) {
  RelaxSpec s = spec(false);
  s.window = 100;
  const auto held_until = [&](long long switch_at, double weight) {
    RelaxationMonitor m(s, 1);
    for (long long step = 1;; ++step) {
      if (step == switch_at + 1) m.set_step_weight(weight);
      const auto v = m.observe(50.0, 1.0);
      if (v != V::kContinue) return std::make_pair(v, step);
    }
  };
  EXPECT_EQ(held_until(-1, 1), std::make_pair(V::kJammed, 105LL));
  EXPECT_EQ(held_until(50, 5), std::make_pair(V::kJammed, 61LL));
  EXPECT_EQ(held_until(0, 5), std::make_pair(V::kJammed, 21LL));
  // A weight that is five up to rounding counts as five.
  EXPECT_EQ(held_until(50, 0.1 / 0.02), std::make_pair(V::kJammed, 61LL));
}

TEST(RelaxationMonitor, CreepStopsAHypostaticPackingOnceAWholeWindowFailedTheCount) {
  // The first window is the settling after compression and is not counted: samples from step
  // 21 on, the 21st of them at step 41.
  const auto [v, step] = run(spec(true), falling, always);
  EXPECT_EQ(v, V::kCreep);
  EXPECT_EQ(step, 41);
}

TEST(RelaxationMonitor, ANetworkThatFailsTheCountOnlyWhileSettlingIsNotCreep) {
  // Hypostatic at the 21 samples that span the first window, rigid after it: the case that
  // made the first window not count (a frictionless Hertz packing at N = 512 stopped at the
  // end of its first window, yet jammed later).
  const auto [v, step] = run(spec(true), falling, [](long long s) { return s <= 21; });
  EXPECT_EQ(v, V::kExhausted);
}

TEST(RelaxationMonitor, WithoutStopOnCreepTheSameHistoryRunsToItsEnd) {
  int asked = 0;
  const auto [v, step] = run(spec(false), falling, [&](long long) { return ++asked > 0; });
  EXPECT_EQ(v, V::kExhausted);
  EXPECT_EQ(step, 1000);
  EXPECT_EQ(asked, 0);  // the network is not even counted
}

TEST(RelaxationMonitor, OneRigidSampleRestartsTheWindow) {
  const auto [v, step] = run(spec(true), falling, [](long long s) { return s != 30; });
  EXPECT_EQ(v, V::kCreep);
  EXPECT_EQ(step, 30 + 21);
}

TEST(RelaxationMonitor, ARigidNetworkLosingPressureIsNotCreep) {
  const auto [v, step] = run(spec(true), falling, [](long long) { return false; });
  EXPECT_EQ(v, V::kExhausted);
}

TEST(RelaxationMonitor, AHypostaticNetworkWhosePressureHoldsIsLeftToTheJammedTest) {
  // Jammed here; the worker's final Maxwell count then calls it creep (run_job.cpp).
  const auto [v, step] = run(
      spec(true), [](long long) { return 5.0; }, always);
  EXPECT_EQ(v, V::kJammed);
  EXPECT_EQ(step, 21);
  // Rising, or falling by less than the tolerance over the window: not creep either.
  EXPECT_EQ(run(
                spec(true), [](long long s) { return 1.0 + 0.01 * s; }, always)
                .first,
            V::kExhausted);
  EXPECT_EQ(run(
                spec(true), [](long long s) { return 1.0 - 4e-5 * s; }, always)
                .first,
            V::kJammed);
}

TEST(RelaxationMonitor, CountsTheNetworkAtSampleStepsAfterTheFirstWindowOnly) {
  RelaxSpec s = spec(true);
  s.window = 200;  // a sample every 10 steps
  std::vector<long long> asked;
  long long step = 0;
  RelaxationMonitor m(s, 1);
  const std::function<bool()> hypostatic = [&]() {
    asked.push_back(step);
    return false;
  };
  for (step = 1; step <= 255; ++step) m.observe(falling(step), 1.0, hypostatic);
  EXPECT_EQ(asked, (std::vector<long long>{210, 220, 230, 240, 250}));
}

TEST(RelaxationMonitor, FloorsEndRelaxationAsUnjammedWhateverTheNetwork) {
  RelaxationMonitor m(spec(true), 1);
  const std::function<bool()> rigid = [] { return false; };
  EXPECT_EQ(m.observe(1.0, 1.0, rigid), V::kContinue);
  EXPECT_EQ(m.observe(1e-7, 1.0, rigid), V::kContinue);    // kinetic energy still above
  EXPECT_EQ(m.observe(1e-7, 1e-21, rigid), V::kUnjammed);  // both under their floors
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

RelaxSpec certain_spec() {
  RelaxSpec s = spec(false);
  s.stop_when_certain = true;
  s.certain_tolerance = 1e-2;
  s.max_steps = 100000;
  return s;
}
const auto never = [](long long) { return false; };

TEST(RelaxationMonitorCertain, ARigidNetworkWithASettledPressureIsJammedAfterAWindow) {
  // Spread 0.5 % over a window: above the tolerance, so the plain test waits, but within the
  // certain tolerance. The first window does not count; 21 rigid samples end at step 41.
  const auto slow = [](long long s) {
    return 10.0 * (1 + 0.005 * std::exp(-0.001 * s)) + 0.02 * std::sin(s);
  };
  const auto [v, step] = run(certain_spec(), slow, never);
  EXPECT_EQ(v, V::kCertainJammed);
  EXPECT_EQ(step, 41);
  // Without the rule the same history is left to the plain tests.
  EXPECT_NE(run(spec(false), slow, never).first, V::kCertainJammed);
}

TEST(RelaxationMonitorCertain, AHypostaticNetworkDecayingToTheFloorIsUnjammedAfterAWindow) {
  // 100 exp(-0.01 s) reaches the floor 1e-6 at s = 1842, long before max_steps.
  const auto [v, step] = run(certain_spec(), falling, always);
  EXPECT_EQ(v, V::kCertainUnjammed);
  EXPECT_EQ(step, 41);
  // A decay too slow to reach the floor by max_steps is not certain.
  RelaxSpec s = certain_spec();
  s.max_steps = 1000;
  EXPECT_EQ(run(s, falling, always).first, V::kExhausted);
}

TEST(RelaxationMonitorCertain, NoCertaintyWhileTheNetworkChangesOrThePressureIsNotExponential) {
  RelaxSpec s = certain_spec();
  s.max_steps = 2000;
  // Rigid and hypostatic by turns: neither count fills a window.
  const auto flip = [](long long s) { return s % 7 == 0; };
  EXPECT_EQ(run(s, falling, flip).first, V::kExhausted);
  // A hypostatic network whose pressure wobbles (R^2 < 0.98) is not certain.
  const auto wobble = [](long long s) { return 1.0 + 0.5 * std::sin(0.7 * s); };
  EXPECT_EQ(run(s, wobble, always).first, V::kExhausted);
  // A rigid network whose pressure still moves by more than the certain tolerance waits.
  const auto moving = [](long long s) { return 10.0 * std::exp(-0.002 * s); };
  EXPECT_NE(run(s, moving, never).first, V::kCertainJammed);
}

// certain_horizon: a rigid network (never hypostatic) whose pressure falls. With a window of
// 20 samples the halves are 10 samples each.
RelaxSpec horizon_spec(int windows) {
  RelaxSpec s = certain_spec();
  s.certain_horizon = windows;
  return s;
}

TEST(RelaxationMonitorCertain, AFallingPressureProjectedToTheFloorWithinTheHorizonIsUnjammed) {
  // 1e3 exp(-0.1 s) falls by 1 in ln P per half window at an unchanging rate, so the floor
  // 1e-6 is 10 ln(P / 1e-6) steps away: within 3 windows (60 steps) once ln(P / 1e-6) <= 6,
  // from s = (ln 1e9 - 6) / 0.1 = 147.2 on. The network passes the count throughout.
  const auto fall = [](long long s) { return 1e3 * std::exp(-0.1 * static_cast<double>(s)); };
  const auto [v, step] = run(horizon_spec(3), fall, never);
  EXPECT_EQ(v, V::kCertainFall);
  EXPECT_EQ(step, 148);
  // A longer horizon stops it sooner: 6 windows from ln(P / 1e-6) <= 12, s >= 87.2.
  EXPECT_EQ(run(horizon_spec(6), fall, never), std::make_pair(V::kCertainFall, 88LL));
  // Without the horizon a rigid network is never projected: the hypostatic rule alone applies.
  EXPECT_EQ(run(horizon_spec(0), fall, never).first, V::kExhausted);
}

TEST(RelaxationMonitorCertain, APressureSettlingFarAboveTheFloorIsNotProjectedToIt) {
  // P_inf + 1e4 exp(-0.1 s): ln P falls at nearly the full rate while P >> P_inf, then its fall
  // slows faster than the projection allows, and the rigid network ends certain-jammed.
  for (double plateau : {10.0, 1e-2}) {  // 1e7 and 1e4 times the floor
    const auto settle = [plateau](long long s) {
      return plateau + 1e4 * std::exp(-0.1 * static_cast<double>(s));
    };
    EXPECT_EQ(run(horizon_spec(3), settle, never).first, V::kCertainJammed) << plateau;
  }
  // The rule's limit: a plateau within the fall the horizon projects (here e^6 = 400 times the
  // floor) is reached only after the projection has fired, so it is taken for the floor. That
  // is why the horizon is a few windows: real jammed packings settle far above the floor.
  const auto near = [](long long s) {
    return 1e-5 + 1e4 * std::exp(-0.1 * static_cast<double>(s));
  };
  EXPECT_EQ(run(horizon_spec(3), near, never).first, V::kCertainFall);
}

TEST(RelaxationMonitorCertain, TheHorizonIsDampedMdOnly) {
  // FIRE's pressure near phi_c falls in jammed packings too (docs/performance.md).
  RelaxSpec s = horizon_spec(3);
  s.method = contract::RelaxMethod::fire;
  const auto fall = [](long long t) { return 1e3 * std::exp(-0.1 * static_cast<double>(t)); };
  EXPECT_EQ(run(s, fall, never).first, V::kExhausted);
}

}  // namespace
}  // namespace jamlab
