// A contact's forces, torques and spring must not depend on where in a batch it falls: a thread
// split, a list rebuild or a neighbouring contact coming or going moves it, and one thread's
// bits must then stay one thread's bits. The compiler runs the batch's arithmetic as a main
// vector loop of 16 lanes and a remainder of 8, and with contracted multiply-adds those two can
// round differently: before the tangential force was written as an explicit fma, a contact in
// the first 16 lanes of a batch of 16 or more got a force one bit away from the same contact
// anywhere else, for Hertz-Mindlin at finite and infinite mu.
#include "core/contact_batch.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "core/scene_physics.hpp"
#include "test_scenes.hpp"

namespace jamlab {
namespace {

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Contact c joins grains 2c and 2c + 1 (list entry c) along its own random axis, overlap 1%.
struct Contacts {
  static constexpr int kMax = ContactBatch<HertzFrictionless>::kCapacity;
  Particles p;
  std::vector<Vec3> d;
  std::vector<Vec3> spring;
  double radius;

  Contacts(const SceneSpec& s, bool spin) : radius(s.radius) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0, 1);
    p.resize(2 * kMax, spin);
    std::fill(p.radius.begin(), p.radius.end(), s.radius);
    p.set_masses(s.density);
    const double v = 0.05 * s.radius / reference_time(s);  // [m/s]
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vel[i] = Vec3{g(rng), g(rng), g(rng)} * v;
      if (spin) p.omega[i] = Vec3{g(rng), g(rng), g(rng)} * (v / s.radius);
    }
    for (int c = 0; c < kMax; ++c) {
      Vec3 axis{g(rng), g(rng), g(rng)};
      axis *= 1 / std::sqrt(dot(axis, axis));
      d.push_back(axis * (2 * 0.99 * s.radius));
      spring.push_back(Vec3{g(rng), g(rng), g(rng)} * (1e-4 * s.radius));
    }
  }
};

struct Outcome {
  Vec3 fi, fj, ti, tj, spring;
};

// A batch of n contacts with contact 0 in slot `at` and contacts 1, 2, ... in the others.
template <class Law>
Outcome contact_zero_at(const Contacts& c, const Law& law, double dt, int n, int at) {
  auto batch = std::make_unique<ContactBatch<Law>>();
  for (int m = 0, other = 1; m < n; ++m) {
    const int k = m == at ? 0 : other++;
    const Vec3 d = c.d[k];
    batch->put(m, 2 * k, 2 * k + 1, k, d, c.radius, c.radius);
  }
  std::vector<Vec3> spring = c.spring;
  std::vector<Vec3> force(c.p.size()), torque(c.p.size());
  ForceTally tally;
  batch->evaluate(n, law, c.p, spring.data(), dt, tally);
  batch->scatter(n, force.data(), torque.data(), spring.data(), SpillSink{});
  EXPECT_EQ(tally.contacts, n);
  return {force[0], force[1], torque[0], torque[1], spring[0]};
}

template <class Law>
void expect_place_independent(const SceneSpec& s, const Law& law) {
  const Contacts c(s, Law::kTangential);
  const double dt = 0.05 * reference_time(s);
  const Outcome alone = contact_zero_at(c, law, dt, 1, 0);
  ASSERT_GT(std::abs(alone.fi.x) + std::abs(alone.fi.y) + std::abs(alone.fi.z), 0);
  int places = 0;
  auto check = [&](int n, int at) {
    const Outcome o = contact_zero_at(c, law, dt, n, at);
    ++places;
    EXPECT_TRUE(same_bits(o.fi, alone.fi) && same_bits(o.fj, alone.fj))
        << Law::kName << ": force differs in slot " << at << " of a batch of " << n;
    if constexpr (Law::kTangential) {
      EXPECT_TRUE(same_bits(o.ti, alone.ti) && same_bits(o.tj, alone.tj))
          << Law::kName << ": torque differs in slot " << at << " of a batch of " << n;
      EXPECT_TRUE(same_bits(o.spring, alone.spring))
          << Law::kName << ": spring differs in slot " << at << " of a batch of " << n;
    }
  };
  // Every slot of every batch up to 40 (main loop, remainder, padding), and a full batch.
  for (int n = 1; n <= 40; ++n)
    for (int at = 0; at < n; ++at) check(n, at);
  for (int at : {0, 15, 16, 100, Contacts::kMax - 1}) check(Contacts::kMax, at);
  EXPECT_EQ(places, 40 * 41 / 2 + 5);
}

TEST(ContactBatch, HertzMindlinBitsDoNotDependOnTheSlot) {
  const SceneSpec s = test::glass(0.3);
  expect_place_independent(s, make_hertz_mindlin<true>(s));
}

TEST(ContactBatch, HertzMindlinInfiniteFrictionBitsDoNotDependOnTheSlot) {
  const SceneSpec s = test::glass(0.3);
  expect_place_independent(s, make_hertz_mindlin<false>(s));
}

TEST(ContactBatch, FrictionlessBitsDoNotDependOnTheSlot) {
  const SceneSpec s = test::glass(0);
  HertzFrictionless law;
  law.kn = make_hertz_normal(s).kn;
  expect_place_independent(s, law);
}

TEST(ContactBatch, EmulsionBitsDoNotDependOnTheSlot) {
  SceneSpec s = test::glass(0);  // 100-um grains of silicone oil's density and tension
  s.force_law = ForceLawKind::kEmulsionNonlinear;
  s.density = 970;
  s.surface_tension = 0.0098;
  expect_place_independent(s, make_emulsion_nonlinear(s));
  s.force_law = ForceLawKind::kEmulsionLinear;
  expect_place_independent(s, make_emulsion_linear(s));
}

}  // namespace
}  // namespace jamlab
