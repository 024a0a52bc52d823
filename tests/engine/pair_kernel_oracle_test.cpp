// The batched contact kernel against the one-pair-at-a-time reference (the oracle), for every
// force law, on a dense random periodic packing with more contacts than one batch holds,
// pairs through the periodic images, springs at and below the Coulomb limit, and list pairs
// that do not touch but carry a stale spring. Also: a row split as the threads use it, and
// the claim that the bits do not depend on the list's skin.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/pair_kernel.hpp"
#include "core/pair_kernel_reference.hpp"
#include "core/random_stream.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

constexpr std::size_t kN = 700;

SceneSpec droplets() {
  SceneSpec s;
  s.material = "silicone_droplets";
  s.force_law = ForceLawKind::kEmulsionNonlinear;
  s.radius = 1e-6;
  s.density = 1000;
  s.surface_tension = 9.8e-3;
  return s;
}

// Random centres in a periodic box at phi = 0.75 (heavy overlaps), radii 0.8 to 1.2 R,
// random velocities and spins.
System dense_packing(const SceneSpec& s, bool rotational, double skin) {
  System sys;
  sys.particles.resize(kN, rotational);
  RandomStream rng(11);
  double volume = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    sys.particles.radius[i] = s.radius * (0.8 + 0.4 * rng.uniform());
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(sys.particles.radius[i], 3);
  }
  sys.box.edge = std::cbrt(volume / 0.75);
  const double speed = 1e-3 * s.radius / 1e-9;  // a thousandth of a radius per nanosecond
  for (std::size_t i = 0; i < kN; ++i) {
    sys.particles.pos[i] = Vec3{rng.uniform(), rng.uniform(), rng.uniform()} * sys.box.edge;
    sys.particles.vel[i] =
        Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * speed;
    if (rotational)
      sys.particles.omega[i] =
          Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * (speed / s.radius);
  }
  sys.particles.set_masses(s.density);
  sys.list.set_skin(skin * s.radius);
  sys.list.build(sys.particles, sys.box);
  sys.history.reset(sys.list);
  return sys;
}

// Springs for every list pair, touching or not, of random direction and a length up to
// twice `scale` [N]: many start beyond the Coulomb limit.
void seed_springs(System& sys, double scale) {
  RandomStream rng(5);
  for (Vec3& s : sys.history.spring)
    s = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} * (4 * scale);
}

double largest(const std::vector<Vec3>& v) {
  double m = 0;
  for (const Vec3& x : v) m = std::max(m, norm(x));
  return m;
}

void expect_close(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double rel,
                  const char* what) {
  ASSERT_EQ(a.size(), b.size());
  const double tol = rel * std::max(largest(a), std::numeric_limits<double>::min());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LT(norm(a[i] - b[i]), tol) << what << " " << i;
}

// Runs `steps` evaluations with each kernel on identical copies and compares everything.
template <class Law>
void compare_with_reference(const SceneSpec& s, const Law& law, double spring_scale) {
  System fast = dense_packing(s, Law::kTangential, 0.3);
  if constexpr (Law::kTangential) seed_springs(fast, spring_scale);
  System ref = fast;
  const double dt = 1e-9;
  for (int step = 0; step < 3; ++step) {
    const ForceTally tf =
        compute_contact_forces(fast.particles, fast.box, fast.list, &fast.history, law, dt);
    std::fill(ref.particles.force.begin(), ref.particles.force.end(), Vec3{});
    std::fill(ref.particles.torque.begin(), ref.particles.torque.end(), Vec3{});
    const ForceTally tr = reference_contact_forces(
        ref.particles, ref.box, ref.list, &ref.history, law, dt, 0, kN, ref.particles.force.data(),
        Law::kTangential ? ref.particles.torque.data() : nullptr);
    ASSERT_GT(tr.contacts, 2 * 256) << "the packing must fill several batches";
    EXPECT_EQ(tf.contacts, tr.contacts);
    EXPECT_NEAR(tf.virial_trace, tr.virial_trace, 1e-12 * std::abs(tr.virial_trace));
    EXPECT_NEAR(tf.max_overlap, tr.max_overlap, 1e-15 * tr.max_overlap);
    EXPECT_NEAR(tf.max_overlap_ratio, tr.max_overlap_ratio, 1e-14 * tr.max_overlap_ratio);
    expect_close(fast.particles.force, ref.particles.force, 1e-12, "force");
    if constexpr (Law::kTangential) {
      expect_close(fast.particles.torque, ref.particles.torque, 1e-12, "torque");
      expect_close(fast.history.spring, ref.history.spring, 1e-12, "spring");
      long cleared = 0;  // the stale springs of pairs that do not touch are gone in both
      for (const Vec3& sp : fast.history.spring) cleared += sp == Vec3{};
      EXPECT_GT(cleared, 0);
    }
  }
}

TEST(PairKernelOracle, HertzFrictionless) {
  HertzFrictionless law;
  law.kn = make_hertz_normal(test::glass(0)).kn;
  compare_with_reference(test::glass(0), law, 0);
}

TEST(PairKernelOracle, HertzMindlinCoulomb) {
  const SceneSpec s = test::glass(0.3);
  // Springs up to twice 0.3 of a typical normal force: some slide, some stick.
  const double fn = make_hertz_normal(s).normal(0.02 * s.radius, s.radius);
  compare_with_reference(s, make_hertz_mindlin<true>(s), 0.3 * fn);
}

TEST(PairKernelOracle, HertzMindlinInfiniteFriction) {
  const SceneSpec s = test::glass(std::numeric_limits<double>::infinity());
  const double fn = make_hertz_normal(s).normal(0.02 * s.radius, s.radius);
  compare_with_reference(s, make_hertz_mindlin<false>(s), fn);
}

TEST(PairKernelOracle, EmulsionNonlinear) {
  compare_with_reference(droplets(), make_emulsion_nonlinear(droplets()), 0);
}

TEST(PairKernelOracle, EmulsionLinear) {
  SceneSpec s = droplets();
  s.force_law = ForceLawKind::kEmulsionLinear;
  compare_with_reference(s, make_emulsion_linear(s), 0);
}

// Rows split in two, each half into its own buffer, as two threads do: the halves add up to
// the whole, and the contacts are counted once.
TEST(PairKernelOracle, RowSplitAddsUpToTheWhole) {
  const SceneSpec s = test::glass(0.3);
  const auto law = make_hertz_mindlin<true>(s);
  System whole = dense_packing(s, true, 0.3);
  System split = whole;
  const ForceTally tw =
      compute_contact_forces(whole.particles, whole.box, whole.list, &whole.history, law, 1e-9);
  std::vector<Vec3> fa(kN), fb(kN), qa(kN), qb(kN);
  const std::size_t cut = kN / 3;
  const ForceTally ta =
      accumulate_contact_forces(split.particles, split.box, split.list, &split.history, law, 1e-9,
                                0, cut, fa.data(), qa.data());
  const ForceTally tb =
      accumulate_contact_forces(split.particles, split.box, split.list, &split.history, law, 1e-9,
                                cut, kN, fb.data(), qb.data());
  EXPECT_EQ(ta.contacts + tb.contacts, tw.contacts);
  EXPECT_NEAR(ta.virial_trace + tb.virial_trace, tw.virial_trace, 1e-12 * tw.virial_trace);
  for (std::size_t i = 0; i < kN; ++i) {
    fa[i] += fb[i];
    qa[i] += qb[i];
  }
  expect_close(fa, whole.particles.force, 1e-12, "force");
  expect_close(qa, whole.particles.torque, 1e-12, "torque");
  EXPECT_EQ(split.history.records(split.list).size(), whole.history.records(whole.list).size());
}

// The prefetching gather (used from kPrefetchFrom particles on, past this test's size) only
// adds loads ahead: forces, torques and springs are bit for bit those of the plain one, over
// the whole list and over a row range that ends before the list does.
TEST(PairKernelOracle, PrefetchChangesNoBit) {
  const SceneSpec s = test::glass(0.3);
  const auto law = make_hertz_mindlin<true>(s);
  System plain = dense_packing(s, true, 0.3);
  System ahead = plain;
  for (std::size_t end : {kN, kN / 2}) {
    std::vector<Vec3> fa(kN), fb(kN), qa(kN), qb(kN);
    const ForceTally ta = accumulate_rows<decltype(law), false>(
        plain.particles, plain.box, plain.list, &plain.history, law, 1e-9, 0, end, fa.data(),
        qa.data(), SpillSink{});
    const ForceTally tb =
        accumulate_rows<decltype(law), true>(ahead.particles, ahead.box, ahead.list, &ahead.history,
                                             law, 1e-9, 0, end, fb.data(), qb.data(), SpillSink{});
    EXPECT_EQ(ta.contacts, tb.contacts);
    EXPECT_EQ(ta.virial_trace, tb.virial_trace);
    for (std::size_t i = 0; i < kN; ++i) {
      ASSERT_EQ(fa[i].x, fb[i].x) << i;
      ASSERT_EQ(fa[i].y, fb[i].y) << i;
      ASSERT_EQ(fa[i].z, fb[i].z) << i;
      ASSERT_EQ(qa[i].x, qb[i].x) << i;
    }
    ASSERT_EQ(plain.history.spring.size(), ahead.history.spring.size());
    for (std::size_t k = 0; k < plain.history.spring.size(); ++k)
      ASSERT_EQ(plain.history.spring[k].x, ahead.history.spring[k].x) << k;
  }
}

// The same packing listed with a thin and a thick skin: identical bits, because both the
// sums and the batches run over the touching pairs in list order only.
TEST(PairKernelOracle, BitsDoNotDependOnTheSkin) {
  const SceneSpec s = test::glass(0.3);
  const auto law = make_hertz_mindlin<true>(s);
  System thin = dense_packing(s, true, 0.05);
  System thick = dense_packing(s, true, 0.8);
  ASSERT_GT(thick.list.pairs(), thin.list.pairs() + kN);
  ForceTally a, b;
  for (int step = 0; step < 3; ++step) {
    a = compute_contact_forces(thin.particles, thin.box, thin.list, &thin.history, law, 1e-9);
    b = compute_contact_forces(thick.particles, thick.box, thick.list, &thick.history, law, 1e-9);
  }
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.virial_trace),
            std::bit_cast<std::uint64_t>(b.virial_trace));
  for (std::size_t i = 0; i < kN; ++i) {
    ASSERT_EQ(thin.particles.force[i], thick.particles.force[i]) << i;
    ASSERT_EQ(thin.particles.torque[i], thick.particles.torque[i]) << i;
  }
  const auto ra = thin.history.records(thin.list), rb = thick.history.records(thick.list);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t k = 0; k < ra.size(); ++k) ASSERT_EQ(ra[k].force, rb[k].force) << k;
}

}  // namespace
}  // namespace jamlab
