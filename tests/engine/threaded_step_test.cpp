// Two threads split the particles between them and pass the reactions across the split through
// spill slots (thread_buffers.hpp). Where every grain has at most one contact no force is a
// sum of two terms, so the order of summation cannot matter and two threads must give one
// thread's bits exactly: a particle drifted twice or not at all, kicked by the wrong thread,
// or a reaction lost or added twice, shows as a difference. So would a contact whose bits
// depend on its place in a batch, which a split moves (contact_batch_test.cpp): with friction
// that made seed 8 of this scene differ at step 0, until the tangential force became an
// explicit fma.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/contact_count.hpp"
#include "core/integrator.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

// `dimers` touching pairs of grains on a cubic lattice of spacing 8 R, each pair along a
// random axis and (with friction) spinning at random; partners get unrelated indices, so that about
// half of the pairs straddle the threads' split.
System dimer_gas(const SceneSpec& s, int dimers, std::uint64_t seed) {
  const int side = static_cast<int>(std::ceil(std::cbrt(dimers)));
  const double a = 8 * s.radius;
  System sys;
  sys.box.edge = side * a;
  const std::size_t n = 2 * static_cast<std::size_t>(dimers);
  const bool spin = s.friction > 0;  // frictionless scenes carry no rotation
  sys.particles.resize(n, spin);
  std::fill(sys.particles.radius.begin(), sys.particles.radius.end(), s.radius);
  sys.particles.set_masses(s.density);
  std::vector<std::uint32_t> slot(n);
  std::iota(slot.begin(), slot.end(), 0u);
  std::mt19937_64 rng(seed);
  std::shuffle(slot.begin(), slot.end(), rng);
  std::normal_distribution<double> gauss(0, 1);
  const double speed = 0.05 * s.radius / reference_time(s);  // drifts past the skin [m/s]
  for (int d = 0; d < dimers; ++d) {
    const Vec3 site{(d % side + 0.5) * a, (d / side % side + 0.5) * a, (d / side / side + 0.5) * a};
    Vec3 axis{gauss(rng), gauss(rng), gauss(rng)};
    axis *= 1 / std::sqrt(dot(axis, axis));
    const Vec3 drift = Vec3{gauss(rng), gauss(rng), gauss(rng)} * speed;
    for (int side_of_pair : {0, 1}) {
      const std::uint32_t i = slot[2 * d + side_of_pair];
      const double sign = side_of_pair == 0 ? 1 : -1;
      sys.particles.pos[i] = site + axis * (sign * 0.995 * s.radius);  // overlap 0.01 R
      sys.particles.vel[i] = drift;
      if (spin)
        sys.particles.omega[i] = Vec3{gauss(rng), gauss(rng), gauss(rng)} * (speed / s.radius);
    }
  }
  sys.list.set_skin(0.02 * s.radius);
  return sys;
}

void expect_same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].x == b[i].x && a[i].y == b[i].y && a[i].z == b[i].z)
        << what << " of particle " << i << " differs";
  }
}

// The largest number of touching partners any grain has: the test means nothing past one.
int most_contacts(const System& sys) {
  std::vector<int> per_particle;
  count_contacts(sys, &per_particle);
  return *std::max_element(per_particle.begin(), per_particle.end());
}

template <class Law>
void expect_threads_match_one(const SceneSpec& s, const Law& law, int threads,
                              std::uint64_t seed = 7) {
  const double dt = 0.05 * reference_time(s), damping = 0.02 / reference_time(s);
  System one = dimer_gas(s, 600, seed), two = one;
  VelocityVerlet<Law> serial(law, dt, damping, damping, 1);
  VelocityVerlet<Law> threaded(law, dt, damping, damping, threads);
  serial.evaluate(one);
  threaded.evaluate(two);
  // Pairs whose reaction crosses a split, as the threaded step will make it.
  ThreadBuffers split(threads);
  split.split(two.list, two.particles);
  int straddling = 0;
  for (int t = 0; t < threads; ++t)
    for (std::size_t i = split.begin(t); i < split.end(t); ++i)
      for (std::uint32_t k = two.list.row_start[i]; k < two.list.row_start[i + 1]; ++k)
        straddling += two.list.neighbour[k] >= split.end(t);
  EXPECT_GT(straddling, 100);
  long touching_steps = 0;
  for (int k = 0; k < 400; ++k) {
    // Half the run in a box shrinking affinely, as in a compression.
    const double edge = k < 200 ? one.box.edge * (1 - 2e-6) : 0;
    const StepReport a = serial.step(one, edge);
    const StepReport b = threaded.step(two, edge);
    ASSERT_LE(most_contacts(one), 1) << "step " << k;
    ASSERT_EQ(a.tally.contacts, b.tally.contacts) << "step " << k;
    ASSERT_NEAR(a.kinetic, b.kinetic, 1e-12 * a.kinetic) << "step " << k;  // sums in another order
    touching_steps += a.tally.contacts > 0;
  }
  // The run must have exercised what it checks: contacts, spills and rebuilds.
  EXPECT_GT(touching_steps, 20);
  EXPECT_GT(one.list.builds(), 3);
  EXPECT_EQ(one.list.builds(), two.list.builds());
  expect_same_bits(one.particles.pos, two.particles.pos, "position");
  expect_same_bits(one.particles.vel, two.particles.vel, "velocity");
  expect_same_bits(one.particles.force, two.particles.force, "force");
  if constexpr (Law::kTangential) {
    expect_same_bits(one.particles.omega, two.particles.omega, "angular velocity");
    expect_same_bits(one.particles.torque, two.particles.torque, "torque");
    expect_same_bits(one.history.spring, two.history.spring, "spring");
  }
}

// Spills carry torques with tangential forces and forces alone without (thread_buffers.hpp).
TEST(ThreadedStep, MatchesOneThreadBitForBitWhenEveryGrainHasOneContact) {
  const SceneSpec s = test::glass(0.3);
  for (std::uint64_t seed : {7, 8, 9})
    expect_threads_match_one(s, make_hertz_mindlin<true>(s), 2, seed);
}

// Three threads: the middle one both sends and receives spills.
TEST(ThreadedStep, ThreeThreadsMatchOneBitForBitWhenEveryGrainHasOneContact) {
  const SceneSpec s = test::glass(0.3);
  expect_threads_match_one(s, make_hertz_mindlin<true>(s), 3);
}

TEST(ThreadedStep, FrictionlessMatchesOneThreadBitForBitWhenEveryGrainHasOneContact) {
  const SceneSpec s = test::glass(0);
  HertzFrictionless law;
  law.kn = make_hertz_normal(s).kn;
  expect_threads_match_one(s, law, 2);
}

}  // namespace
}  // namespace jamlab
