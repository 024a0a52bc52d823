// Whole runs through run_job(): checkpoints continue bit for bit, a bad time step ends as
// `unstable` with its cause, and the relaxation classifies jammed and unjammed packings.
#include "core/run_job.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "contract/worker_errors.hpp"
#include "core/checkpoint.hpp"
#include "measure/packing_io.hpp"
#include "temp_dir.hpp"

namespace jamlab {
namespace {

nlohmann::json droplet_job(long long n, double phi) {
  return {{"scene", {{"material", "silicone_droplets"}, {"n", n}, {"seed", 5}}},
          {"protocol",
           {{"phi", phi},
            {"rate", 0.03},
            {"log_every", 100},
            {"relax", {{"window", 1000}, {"max_steps", 20000}}}}}};
}

nlohmann::json grain_job(long long n, double phi, double mu) {
  return {{"scene", {{"material", "glass_beads"}, {"n", n}, {"seed", 9}, {"friction", mu}}},
          {"protocol",
           {{"phi", phi},
            {"rate", 10},
            {"log_every", 100},
            {"relax", {{"window", 1000}, {"max_steps", 6000}}}}}};
}

void expect_same_final_state(const std::string& a, const std::string& b) {
  EXPECT_EQ(test::slurp(a + "/final.extxyz"), test::slurp(b + "/final.extxyz"));
  EXPECT_EQ(test::slurp(a + "/contacts.csv"), test::slurp(b + "/contacts.csv"));
}

void write_outputs(const RunOutcome& out, const std::string& dir) {
  measure::write_extxyz(dir + "/final.extxyz", out.packing, out.extras);
  measure::write_contacts_csv(dir + "/contacts.csv", out.packing);
}

// Compressing to phi in one go, or to a checkpoint at phi_1 < phi and on from there, gives the
// identical trajectory: the basis of bisection by branching.
TEST(Checkpoint, BranchingFromACompressionCheckpointIsBitIdentical) {
  for (const nlohmann::json& base : {grain_job(300, 0.62, 0.3), droplet_job(300, 0.66)}) {
    test::TempDir dir;
    nlohmann::json straight = base;
    straight["protocol"]["checkpoint_phi"] = {0.45, 0.55};
    const RunOutcome a = run_job(parse_job(straight), dir / "a");
    ASSERT_NE(a.status, contract::ResultStatus::unstable) << a.message;
    ASSERT_EQ(a.checkpoints.size(), 2u);
    write_outputs(a, dir / "a");
    nlohmann::json branch = base;
    branch["protocol"]["start"] = {{"kind", "checkpoint"},
                                   {"path", dir / ("a/" + a.checkpoints[1].path)}};
    const RunOutcome b = run_job(parse_job(branch), dir / "b");
    write_outputs(b, dir / "b");
    expect_same_final_state(dir / "a", dir / "b");
    EXPECT_EQ(a.pressure, b.pressure);
    EXPECT_EQ(a.steps, b.steps + a.checkpoints[1].step);
    EXPECT_LT(b.compression_steps, a.compression_steps);
  }
}

// Stop after k steps, write a checkpoint, continue: the same state as never stopping.
TEST(Checkpoint, StopAndContinueGivesTheIdenticalFinalState) {
  test::TempDir dir;
  nlohmann::json prep = grain_job(400, 0.63, 0.3);
  prep["protocol"]["checkpoint_end"] = true;
  const RunOutcome p = run_job(parse_job(prep), dir / "prep");
  ASSERT_EQ(p.checkpoints.back().path, "checkpoint-end.bin");
  const std::string start = dir / "prep/checkpoint-end.bin";
  auto run_steps = [&](const std::string& from, long long steps, const std::string& out) {
    nlohmann::json j = grain_job(400, 0.63, 0.3);
    j["protocol"] = {{"kind", "run"},
                     {"steps", steps},
                     {"checkpoint_end", true},
                     {"start", {{"kind", "checkpoint"}, {"path", from}}}};
    j["scene"]["damping"] = 0;  // undamped: springs and rotations keep changing
    const RunOutcome o = run_job(parse_job(j), out);
    write_outputs(o, out);
    return o;
  };
  run_steps(start, 3000, dir / "whole");
  run_steps(start, 1234, dir / "first");
  run_steps(dir / "first/checkpoint-end.bin", 3000 - 1234, dir / "second");
  expect_same_final_state(dir / "whole", dir / "second");
  // The checkpoints themselves are identical too (springs included) apart from the job text.
  CheckpointMeta m1, m2;
  const System s1 = read_checkpoint(dir / "whole/checkpoint-end.bin", &m1);
  const System s2 = read_checkpoint(dir / "second/checkpoint-end.bin", &m2);
  EXPECT_EQ(s1.step, s2.step);
  ASSERT_EQ(s1.pending_springs.size(), s2.pending_springs.size());
  ASSERT_GT(s1.pending_springs.size(), 500u);
  for (std::size_t k = 0; k < s1.pending_springs.size(); ++k) {
    EXPECT_EQ(s1.pending_springs[k].i, s2.pending_springs[k].i);
    EXPECT_EQ(s1.pending_springs[k].force, s2.pending_springs[k].force);
  }
}

TEST(Checkpoint, CorruptOrTruncatedFilesAreRefused) {
  test::TempDir dir;
  nlohmann::json j = droplet_job(100, 0.5);
  j["protocol"]["checkpoint_end"] = true;
  run_job(parse_job(j), dir.str());
  std::string bytes = test::slurp(dir / "checkpoint-end.bin");
  {
    std::ofstream(dir / "cut.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    bytes[bytes.size() / 2] ^= 1;
    std::ofstream(dir / "flip.bin", std::ios::binary) << bytes;
  }
  EXPECT_THROW(read_checkpoint(dir / "cut.bin"), std::runtime_error);
  EXPECT_THROW(read_checkpoint(dir / "flip.bin"), std::runtime_error);
}

// Ten times the default time step: a clear `unstable` with its cause, no numbers.
TEST(Stability, TenfoldTimeStepEndsUnstableWithACause) {
  for (nlohmann::json j :
       {droplet_job(300, 0.68), grain_job(300, 0.64, 0.3), grain_job(300, 0.68, 0.0)}) {
    test::TempDir dir;
    j["protocol"]["dt_fraction"] = 1.0;
    const RunOutcome out = run_job(parse_job(j), dir.str());
    EXPECT_EQ(out.status, contract::ResultStatus::unstable) << j.dump();
    EXPECT_NE(out.message.find("reduce protocol.dt_fraction"), std::string::npos) << out.message;
    EXPECT_GE(out.unstable_step, 0);
    EXPECT_TRUE(out.packing.position.empty());  // nothing to report as a result
  }
}

TEST(Stability, DefaultTimeStepIsStableWithMargin) {
  for (const nlohmann::json& j : {droplet_job(300, 0.68), grain_job(300, 0.64, 0.3)}) {
    test::TempDir dir;
    const RunOutcome out = run_job(parse_job(j), dir.str());
    EXPECT_NE(out.status, contract::ResultStatus::unstable) << out.message;
    EXPECT_LT(out.omega_dt_end, 1.0);
  }
}

TEST(Stability, CompressionFarTooFastEndsUnstable) {
  test::TempDir dir;
  nlohmann::json j = grain_job(300, 0.64, 0.3);
  j["protocol"]["rate"] = 2e4;  // the box edge moves about a radius a step
  const RunOutcome out = run_job(parse_job(j), dir.str());
  EXPECT_EQ(out.status, contract::ResultStatus::unstable);
  EXPECT_FALSE(out.message.empty());
}

TEST(Relaxation, ClassifiesJammedAboveAndUnjammedBelowRandomClosePacking) {
  test::TempDir dir;
  const RunOutcome hi = run_job(parse_job(droplet_job(300, 0.68)), dir / "hi");
  EXPECT_EQ(hi.status, contract::ResultStatus::converged);
  EXPECT_EQ(hi.classification, contract::Classification::jammed);
  EXPECT_GT(hi.pressure, 1.0);
  const RunOutcome lo = run_job(parse_job(droplet_job(300, 0.55)), dir / "lo");
  EXPECT_EQ(lo.status, contract::ResultStatus::converged);
  EXPECT_EQ(lo.classification, contract::Classification::unjammed);
  EXPECT_LT(lo.pressure, parse_job(droplet_job(300, 0.55)).protocol.relax.pressure_floor);
  EXPECT_LT(lo.relax_steps, hi.relax_steps);  // stopped as soon as the answer was certain
}

// Droplets at phi = 0.625, below this history's phi_c: a hypostatic network creeping towards
// zero pressure, which damped MD has not finished in 3e5 steps. relax.stop_on_creep gives the
// same answer in a sixth of the steps. Above phi_c (0.635) it must change nothing: counting
// the network reads the state and never writes it.
TEST(Relaxation, StopOnCreepEndsAHypostaticPackingEarlyWithTheSameAnswer) {
  test::TempDir dir;
  auto job = [](double phi, bool creep) {
    nlohmann::json j = droplet_job(128, phi);
    j["protocol"]["relax"] = {{"window", 5000}, {"max_steps", 300000}, {"stop_on_creep", creep}};
    return parse_job(j);
  };
  const RunOutcome plain = run_job(job(0.625, false), dir / "plain");
  const RunOutcome creep = run_job(job(0.625, true), dir / "creep");
  EXPECT_EQ(plain.classification, contract::Classification::unjammed);
  EXPECT_EQ(creep.classification, contract::Classification::unjammed);
  EXPECT_EQ(creep.status, contract::ResultStatus::converged);
  EXPECT_EQ(creep.message.rfind("creep", 0), 0u) << creep.message;
  EXPECT_FALSE(creep.rigidity.rigid());
  EXPECT_LT(creep.relax_steps * 4, plain.relax_steps);
  EXPECT_GE(creep.relax_steps, 10000);  // the settling window, then a whole window
  const RunOutcome jammed = run_job(job(0.635, true), dir / "jammed");
  const RunOutcome reference = run_job(job(0.635, false), dir / "reference");
  EXPECT_EQ(jammed.classification, contract::Classification::jammed);
  EXPECT_EQ(jammed.relax_steps, reference.relax_steps);
  EXPECT_EQ(jammed.pressure, reference.pressure);
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// Two threads: the same bits on every run; against one thread only the summation order
// differs, so the packings agree closely but not bit for bit.
// relax.max_steps = N runs N relaxation steps, and the counts add up: every step of the run
// is a compression step or a relaxation step.
TEST(Relaxation, MaxStepsIsTheNumberOfRelaxationStepsAndCountsAddUp) {
  test::TempDir dir;
  for (long long max_steps : {1LL, 50LL, 777LL}) {
    nlohmann::json j = grain_job(300, 0.62, 0.3);
    j["protocol"]["relax"] = {{"window", 100000}, {"max_steps", max_steps}};
    const RunOutcome out = run_job(parse_job(j), dir / std::to_string(max_steps));
    ASSERT_EQ(out.status, contract::ResultStatus::not_converged) << out.message;
    EXPECT_EQ(out.relax_steps, max_steps);
    EXPECT_EQ(out.compression_steps + out.relax_steps, out.steps);
    // A window longer than the run never fills: the message says so instead of "spread inf".
    EXPECT_NE(out.message.find("the window of relax.window = 100000 steps never filled"),
              std::string::npos)
        << out.message;
    EXPECT_EQ(out.message.find("inf"), std::string::npos) << out.message;
  }
  nlohmann::json j = grain_job(300, 0.62, 0.3);
  const RunOutcome out = run_job(parse_job(j), dir / "converged");
  EXPECT_EQ(out.compression_steps + out.relax_steps, out.steps) << out.message;
}

TEST(Threads, DeterministicForAGivenCountAndCloseAcrossCounts) {
  test::TempDir dir;
  const nlohmann::json j = grain_job(1000, 0.63, 0.3);
  RunHooks two;
  two.threads = 2;
  const RunOutcome a = run_job(parse_job(j), dir / "a", two);
  const RunOutcome b = run_job(parse_job(j), dir / "b", two);
  const RunOutcome one = run_job(parse_job(j), dir / "one");
  write_outputs(a, dir / "a");
  write_outputs(b, dir / "b");
  expect_same_final_state(dir / "a", dir / "b");
  EXPECT_EQ(a.pressure, b.pressure);
  EXPECT_NEAR(a.pressure / one.pressure, 1.0, 0.05);
  EXPECT_EQ(a.classification, one.classification);
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// A user's own configuration: two glass beads approaching head-on, read from extended XYZ
// with their velocities; after the impact they fly apart with the same speed (no damping).
TEST(ExtxyzStart, TwoBodyImpactFromAUserFile) {
  test::TempDir dir;
  measure::Packing pk;
  const double r = 1e-4, gap = 1e-6, v = 0.5;
  pk.box = 40 * r;
  pk.position = {{20 * r - r - gap, 20 * r, 20 * r}, {20 * r + r + gap, 20 * r, 20 * r}};
  pk.velocity = {{v, 0, 0}, {-v, 0, 0}};
  pk.radius = {r, r};
  pk.mass = {1, 1};  // ignored: masses follow from the scene's density
  measure::write_extxyz(dir / "pair.extxyz", pk, {});
  const nlohmann::json j = {
      {"scene", {{"material", "glass_beads"}, {"n", 2}, {"damping", 0}, {"friction", 0.3}}},
      {"protocol",
       {{"kind", "run"},
        {"steps", 4000},
        {"dt_fraction", 0.02},
        {"start", {{"kind", "extxyz"}, {"path", dir / "pair.extxyz"}}}}}};
  const RunOutcome out = run_job(parse_job(j), dir / "out");
  ASSERT_EQ(out.status, contract::ResultStatus::converged) << out.message;
  ASSERT_EQ(out.packing.velocity.size(), 2u);
  EXPECT_NEAR(out.packing.velocity[0][0] / -v, 1.0, 1e-4);  // bounced back
  EXPECT_NEAR(out.packing.velocity[1][0] / v, 1.0, 1e-4);
  EXPECT_TRUE(out.packing.contacts.empty());  // separated again
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// FIRE and damped MD relax the same compressed droplets to the same packing, FIRE in fewer
// steps; below jamming FIRE finds the unjammed answer.
TEST(Fire, AgreesWithDampedMdAndClassifiesBothSides) {
  test::TempDir dir;
  nlohmann::json md = droplet_job(500, 0.67);
  md["protocol"]["relax"] = {{"window", 2000}, {"max_steps", 200000}};
  nlohmann::json fire = md;
  fire["protocol"]["relax"]["method"] = "fire";
  const RunOutcome a = run_job(parse_job(md), dir / "md");
  const RunOutcome b = run_job(parse_job(fire), dir / "fire");
  ASSERT_EQ(a.classification, contract::Classification::jammed);
  ASSERT_EQ(b.classification, contract::Classification::jammed);
  EXPECT_EQ(b.status, contract::ResultStatus::converged) << b.message;
  EXPECT_NEAR(b.pressure / a.pressure, 1.0, 0.03);
  EXPECT_LT(b.relax_steps, a.relax_steps);
  nlohmann::json below = fire;
  below["protocol"]["phi"] = 0.58;
  const RunOutcome c = run_job(parse_job(below), dir / "below");
  EXPECT_EQ(c.classification, contract::Classification::unjammed);
  EXPECT_EQ(c.status, contract::ResultStatus::converged);
}

// Droplets at phi = 0.630, just above this start's phi_c: FIRE's force criterion takes about
// 1.6e5 iterations while the pressure creeps down. relax.stop_when_certain ends it once the
// network has been rigid for a whole window with the pressure within certain_tolerance, with
// the same answer. Far above phi_c FIRE converges within the first window, and the rule, which
// only reads the state, must leave that run bit for bit as it was.
TEST(Fire, StopWhenCertainGivesTheSameAnswerSooner) {
  test::TempDir dir;
  auto job = [](double phi, bool certain) {
    nlohmann::json j = droplet_job(300, phi);
    j["protocol"]["log_every"] = 1000;
    j["protocol"]["relax"] = {{"method", "fire"},
                              {"window", 2000},
                              {"max_steps", 200000},
                              {"stop_when_certain", certain}};
    return parse_job(j);
  };
  const RunOutcome plain = run_job(job(0.630, false), dir / "plain");
  const RunOutcome certain = run_job(job(0.630, true), dir / "certain");
  ASSERT_EQ(plain.classification, contract::Classification::jammed);
  EXPECT_EQ(certain.classification, plain.classification);
  EXPECT_EQ(certain.status, contract::ResultStatus::converged);
  EXPECT_EQ(certain.message.rfind("certain", 0), 0u) << certain.message;
  EXPECT_TRUE(certain.rigidity.rigid());
  EXPECT_GE(certain.relax_steps, 4000);  // the settling window, then a whole rigid window
  EXPECT_LT(certain.relax_steps * 4, plain.relax_steps);
  const RunOutcome far = run_job(job(0.650, true), dir / "far");
  const RunOutcome far_plain = run_job(job(0.650, false), dir / "far_plain");
  EXPECT_EQ(far.relax_steps, far_plain.relax_steps);
  EXPECT_EQ(far.pressure, far_plain.pressure);
  EXPECT_TRUE(far.message.empty()) << far.message;
}

// Frictional grains at phi = 0.57, below this start's phi_c: the pressure falls to zero over
// about 6,300 steps. relax.certain_horizon stops it as unjammed once the falling pressure is
// projected to the floor within 3 windows, before the hypostatic rule of stop_when_certain
// would. Above phi_c the horizon never fires, so a jammed run is that of stop_when_certain.
TEST(DampedMd, CertainHorizonStopsAFallingPressureSoonerWithTheSameAnswer) {
  test::TempDir dir;
  auto job = [](double phi, bool certain, int horizon) {
    nlohmann::json j = grain_job(300, phi, 0.3);
    j["protocol"]["relax"] = {{"window", 1000}, {"max_steps", 20000}};
    if (certain) j["protocol"]["relax"]["stop_when_certain"] = true;
    if (horizon > 0) j["protocol"]["relax"]["certain_horizon"] = horizon;
    return parse_job(j);
  };
  const RunOutcome plain = run_job(job(0.57, false, 0), dir / "plain");
  const RunOutcome certain = run_job(job(0.57, true, 0), dir / "certain");
  const RunOutcome horizon = run_job(job(0.57, true, 3), dir / "horizon");
  ASSERT_EQ(plain.classification, contract::Classification::unjammed);
  ASSERT_EQ(plain.status, contract::ResultStatus::converged);
  EXPECT_EQ(horizon.classification, plain.classification);
  EXPECT_EQ(horizon.status, contract::ResultStatus::converged);
  EXPECT_NE(horizon.message.find("certain_horizon = 3"), std::string::npos) << horizon.message;
  EXPECT_GT(horizon.pressure, 0);  // stopped on its way down, not at the floor
  EXPECT_LT(horizon.relax_steps * 3, plain.relax_steps);
  EXPECT_LT(horizon.relax_steps, certain.relax_steps);
  const RunOutcome jammed = run_job(job(0.59, true, 3), dir / "jammed");
  const RunOutcome jammed_certain = run_job(job(0.59, true, 0), dir / "jammed_certain");
  ASSERT_EQ(jammed.classification, contract::Classification::jammed);
  EXPECT_EQ(jammed.relax_steps, jammed_certain.relax_steps);
  EXPECT_EQ(jammed.pressure, jammed_certain.pressure);
}

// The rows of a thermo.csv up to step last_step, header left out.
std::string thermo_rows_to(const std::string& path, long long last_step) {
  std::ifstream in(path);
  std::string line, kept;
  std::getline(in, line);  // header
  while (std::getline(in, line) && std::stoll(line.substr(0, line.find(','))) <= last_step)
    kept += line + "\n";
  return kept;
}

// relax.dt_fraction: a compression at a small step, then the relaxation at a five times
// larger one. The compression is the same trajectory as without it (the thermo rows agree bit
// for bit up to its last step), the relaxation takes several times fewer steps, and the packing
// it reaches is the same: one classification, the pressure within a percent.
TEST(DampedMd, RelaxDtFractionChangesTheStepOnlyAfterTheCompression) {
  test::TempDir dir;
  auto job = [](double relax_fraction) {
    nlohmann::json j = grain_job(300, 0.59, 0.3);
    j["protocol"]["dt_fraction"] = 0.02;
    j["protocol"]["relax"] = {{"window", 500}, {"max_steps", 100000}};
    if (relax_fraction > 0) j["protocol"]["relax"]["dt_fraction"] = relax_fraction;
    return parse_job(j);
  };
  const RunOutcome small = run_job(job(0), dir / "small");
  const RunOutcome large = run_job(job(0.1), dir / "large");
  ASSERT_EQ(small.status, contract::ResultStatus::converged) << small.message;
  ASSERT_EQ(large.status, contract::ResultStatus::converged) << large.message;
  EXPECT_EQ(large.dt, small.dt);
  EXPECT_EQ(small.relax_dt, small.dt);
  EXPECT_DOUBLE_EQ(large.relax_dt, 0.1 * large.t_ref);
  EXPECT_DOUBLE_EQ(large.relax_dt, 5 * large.dt);
  ASSERT_EQ(large.compression_steps, small.compression_steps);
  const std::string compressed = thermo_rows_to(dir / "small/thermo.csv", small.compression_steps);
  EXPECT_GT(std::count(compressed.begin(), compressed.end(), '\n'), 10);
  EXPECT_EQ(thermo_rows_to(dir / "large/thermo.csv", large.compression_steps), compressed);
  EXPECT_LT(2 * large.relax_steps, small.relax_steps);
  EXPECT_EQ(large.classification, small.classification);
  EXPECT_NEAR(large.pressure / small.pressure, 1.0, 0.01);
}

// relax.dt_after: the relaxation's first steps at the compression's step, then the larger
// one. Up to the switch the run is the run without it (thermo rows bit for bit); after it the
// window, a span of time, takes a fifth of the steps, and the packing is the same.
TEST(DampedMd, RelaxDtAfterSwitchesTheStepAfterTheRelaxationsFirstSteps) {
  test::TempDir dir;
  constexpr long long kAfter = 500;
  auto job = [&](bool switched) {
    nlohmann::json j = grain_job(300, 0.59, 0.3);
    j["protocol"]["dt_fraction"] = 0.02;
    j["protocol"]["relax"] = {{"window", 500}, {"max_steps", 100000}};
    if (switched) j["protocol"]["relax"].update({{"dt_fraction", 0.1}, {"dt_after", kAfter}});
    return parse_job(j);
  };
  const RunOutcome plain = run_job(job(false), dir / "plain");
  const RunOutcome switched = run_job(job(true), dir / "switched");
  ASSERT_EQ(plain.status, contract::ResultStatus::converged) << plain.message;
  ASSERT_EQ(switched.status, contract::ResultStatus::converged) << switched.message;
  EXPECT_DOUBLE_EQ(switched.relax_dt, 5 * switched.dt);
  ASSERT_EQ(switched.compression_steps, plain.compression_steps);
  const long long switch_step = plain.compression_steps + kAfter;
  const std::string before = thermo_rows_to(dir / "plain/thermo.csv", switch_step);
  EXPECT_GT(std::count(before.begin(), before.end(), '\n'), 10);
  EXPECT_EQ(thermo_rows_to(dir / "switched/thermo.csv", switch_step), before);
  EXPECT_NE(thermo_rows_to(dir / "switched/thermo.csv", switch_step + 100),
            thermo_rows_to(dir / "plain/thermo.csv", switch_step + 100));
  EXPECT_GT(switched.relax_steps, kAfter);
  EXPECT_LT(2 * (switched.relax_steps - kAfter), plain.relax_steps - kAfter);
  EXPECT_EQ(switched.classification, plain.classification);
  EXPECT_NEAR(switched.pressure / plain.pressure, 1.0, 0.01);
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// output.dump_every: one frame every K steps from the start, plus the last state; each frame
// a complete extended XYZ frame whose step and box follow the run.
TEST(Trajectory, DumpEveryWritesAFramePerIntervalAndTheLastState) {
  test::TempDir dir;
  nlohmann::json j = droplet_job(60, 0.5);
  j["output"] = {{"dump_every", 250}};
  const RunOutcome out = run_job(parse_job(j), dir / "t");
  ASSERT_NE(out.status, contract::ResultStatus::unstable) << out.message;
  std::ifstream in(dir / "t/trajectory.extxyz");
  std::string line;
  std::vector<long long> steps;
  std::vector<double> edges;
  while (std::getline(in, line)) {
    ASSERT_EQ(line, "60");
    ASSERT_TRUE(std::getline(in, line));
    const auto s = line.find(" step=");
    ASSERT_NE(s, std::string::npos) << line;
    steps.push_back(std::stoll(line.substr(s + 6)));
    edges.push_back(std::stod(line.substr(line.find("Lattice=\"") + 9)));
    for (int i = 0; i < 60; ++i) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream fields(line);
      int id = -1;
      double x[7];
      fields >> id;
      for (double& v : x) fields >> v;
      ASSERT_TRUE(fields) << line;
      EXPECT_EQ(id, i);
    }
  }
  ASSERT_GE(steps.size(), 3u);
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(steps.back(), out.steps);
  for (std::size_t k = 1; k + 1 < steps.size(); ++k) EXPECT_EQ(steps[k], 250 * (long long)k);
  EXPECT_EQ(static_cast<long long>(steps.size()), out.steps / 250 + 1 + (out.steps % 250 != 0));
  EXPECT_GT(edges.front(), edges.back());  // the box shrank
  EXPECT_DOUBLE_EQ(edges.back(), out.edge);
  // Off by default: no file.
  (void)run_job(parse_job(droplet_job(60, 0.5)), dir / "p");
  EXPECT_FALSE(std::filesystem::exists(dir / "p/trajectory.extxyz"));
}

}  // namespace
}  // namespace jamlab
