// Seeded mutation fuzzing of the checkpoint reader (jamlab::read_checkpoint).
//
// Raw corruption (bit flips, truncation, inserted or deleted bytes, overwritten header words)
// must be refused with std::runtime_error. Corruption behind a recomputed checksum ("resealed",
// as a buggy writer or a deliberate edit would leave it) reaches the field decoding: it may
// read or be refused with std::runtime_error, but nothing else may be thrown, and a corrupt
// count must never make the reader allocate more than the file holds.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/job.hpp"
#include "core/run_job.hpp"
#include "fuzz_util.hpp"

namespace jamlab::fuzz {
namespace {

constexpr std::uint64_t kSeed = 4242;
const int kRawMutations = 5000 * fuzz_scale();
const int kResealedMutations = 5000 * fuzz_scale();

// Header offsets (see core/checkpoint.hpp): "JAMLABCK", u32 version, u64 N, u8 rotational,
// i64 step, f64 time, f64 edge, f64 anchor_edge, i64 anchor_step, f64 dt, u64 job length.
constexpr std::size_t kOffVersion = 8, kOffN = 12, kOffRot = 20, kOffStep = 21, kOffTime = 29,
                      kOffEdge = 37, kOffAnchorEdge = 45, kOffAnchorStep = 53, kOffDt = 61,
                      kOffJsonLen = 69;
constexpr std::size_t kSpringRecordBytes = 32;  // u32 i, u32 j, 3 x f64

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
  return h;
}

// body + its checksum, as write_checkpoint seals a file.
std::string seal(const std::string& body) {
  const std::uint64_t h = fnv1a(body.data(), body.size());
  std::string out = body;
  out.append(reinterpret_cast<const char*>(&h), 8);
  return out;
}

void put_u64(std::string& s, std::size_t at, std::uint64_t v) {
  if (at + 8 <= s.size()) std::memcpy(s.data() + at, &v, 8);
}

// 64 rotational grains on a 4x4x4 lattice, neighbours overlapping, every spring non-zero.
System small_system() {
  System sys;
  sys.box.edge = 8e-3;
  Particles& p = sys.particles;
  p.resize(64, true);
  for (int k = 0; k < 64; ++k) {
    p.pos[k] = {1e-3 + 2e-3 * (k & 3), 1e-3 + 2e-3 * ((k >> 2) & 3), 1e-3 + 2e-3 * ((k >> 4) & 3)};
    p.vel[k] = {1e-3 * k, -1e-3, 2e-3};
    p.force[k] = {1e-4, -1e-4 * k, 0};
    p.omega[k] = {0.1 * k, 0, -0.2};
    p.torque[k] = {0, 1e-9, 0};
    p.radius[k] = 1.0001e-3 + 1e-8 * k;
  }
  p.set_masses(2000);
  sys.list = NeighbourList(2e-4);
  sys.list.build(p, sys.box);
  sys.history.reset(sys.list);
  for (std::size_t k = 0; k < sys.history.spring.size(); ++k)
    sys.history.spring[k] = {1e-6 * (k + 1), -2e-7, 3e-7};
  sys.step = 777;
  sys.time = 7.77e-6;
  sys.anchor_edge = 4.1e-3;
  sys.anchor_step = 100;
  return sys;
}

struct Seed {
  std::string name;
  std::string bytes;
  std::size_t springs = 0;
};

// Two real checkpoints: the hand-made rotational one (with springs) and one written by run_job
// for a tiny frictionless droplet run.
std::vector<Seed> seeds(const TempDir& dir) {
  std::vector<Seed> out;
  {
    const System sys = small_system();
    CheckpointMeta meta;
    meta.dt = 1e-9;
    meta.job_json = R"({"scene":{"material":"glass_beads","n":64}})";
    const std::string path = dir.file("hand.bin");
    write_checkpoint(path, sys, meta);
    CheckpointMeta back;
    const System r = read_checkpoint(path, &back);
    EXPECT_EQ(r.particles.size(), 64u);
    EXPECT_EQ(back.job_json, meta.job_json);
    out.push_back({"hand-made rotational", read_file(path), r.pending_springs.size()});
  }
  {
    const JobSpec job = parse_job(nlohmann::json::parse(R"({
      "scene": {"material": "silicone_droplets", "n": 50, "seed": 5},
      "protocol": {"kind": "run", "steps": 10, "log_every": 5, "checkpoint_end": true}})"));
    const std::string run_dir = dir.file("run");
    std::filesystem::create_directories(run_dir);
    const RunOutcome outcome = run_job(job, run_dir);
    const std::string path = run_dir + "/checkpoint-end.bin";
    EXPECT_TRUE(std::filesystem::exists(path)) << outcome.status << " " << outcome.message;
    if (std::filesystem::exists(path)) {
      const System r = read_checkpoint(path);
      EXPECT_EQ(r.particles.size(), 50u);
      out.push_back({"run_job droplets", read_file(path), r.pending_springs.size()});
    }
  }
  return out;
}

const std::vector<std::uint64_t>& extreme_words() {
  static const std::vector<std::uint64_t> v = {0,
                                               1,
                                               7,
                                               8,
                                               9,
                                               49,
                                               50,
                                               51,
                                               255,
                                               1ull << 31,
                                               1ull << 32,
                                               1ull << 40,
                                               1ull << 56,
                                               1ull << 59,
                                               1ull << 60,
                                               1ull << 61,
                                               1ull << 62,
                                               1ull << 63,
                                               ~0ull,
                                               ~0ull - 8,
                                               ~0ull - 76,
                                               0x0AAAAAAAAAAAAAABull /* 2^64/24 rounded up */,
                                               0x2000000000000001ull,
                                               0x7FF0000000000000ull /* +inf */,
                                               0x7FF8000000000000ull /* nan */,
                                               0xFFF0000000000000ull};
  return v;
}

// A body-level mutation; the last word of `file` is the checksum and is left to the caller.
std::string mutate_body(const std::string& body, const Seed& seed, Rng& rng) {
  std::string s = body;
  switch (rng.below(4)) {
    case 0: {  // overwrite a header or spring-count word
      const std::size_t spring_count_at = body.size() - 8 - kSpringRecordBytes * seed.springs;
      static const std::size_t fixed[] = {kOffVersion,    kOffN,    kOffStep,
                                          kOffTime,       kOffEdge, kOffAnchorEdge,
                                          kOffAnchorStep, kOffDt,   kOffJsonLen};
      const std::size_t at =
          rng.chance(0.2) ? spring_count_at : fixed[rng.below(sizeof fixed / sizeof fixed[0])];
      if (at == kOffVersion) {
        const std::uint32_t v = static_cast<std::uint32_t>(rng.pick(extreme_words()));
        std::memcpy(s.data() + at, &v, 4);
      } else {
        put_u64(s, at, rng.pick(extreme_words()));
      }
      break;
    }
    case 1:  // the rotational flag
      s[kOffRot] = static_cast<char>(rng.below(3) == 0 ? 0 : rng.below(256));
      break;
    default: {
      const int edits = 1 + static_cast<int>(rng.below(3));
      for (int e = 0; e < edits; ++e) s = mutate_bytes(s, rng);
      break;
    }
  }
  return s;
}

void read_once(const std::string& path, const std::string& bytes, bool must_refuse, Tally& t,
               const std::string& how) {
  write_file(path, bytes);
  ++t.executions;
  try {
    CheckpointMeta meta;
    const System sys = read_checkpoint(path, &meta);
    ++t.accepted;
    if (must_refuse)
      t.violation("accepted a corrupt checkpoint (" + how + "), " + std::to_string(bytes.size()) +
                  " bytes");
    if (sys.particles.pos.size() != sys.particles.radius.size() ||
        sys.particles.pos.size() != sys.particles.mass.size())
      t.violation("inconsistent array sizes after " + how);
  } catch (const std::runtime_error& e) {
    ++t.rejected;
    if (std::string(e.what()).empty()) t.violation("empty message after " + how);
  } catch (const std::exception& e) {
    t.violation("threw " + exception_text(e) + " after " + how);
  } catch (...) {
    t.violation("threw a non-std exception after " + how);
  }
}

// Which header word an edit changed, for the failure message.
std::string describe_edit(const std::string& a, const std::string& b) {
  if (a.size() != b.size())
    return "size " + std::to_string(a.size()) + " -> " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) {
      std::uint64_t w = 0;
      std::size_t at = i;
      static const std::size_t words[] = {kOffN,          kOffStep,       kOffTime, kOffEdge,
                                          kOffAnchorEdge, kOffAnchorStep, kOffDt,   kOffJsonLen};
      for (std::size_t o : words)
        if (i >= o && i < o + 8) at = o;
      if (at + 8 <= b.size()) std::memcpy(&w, b.data() + at, 8);
      char buf[96];
      std::snprintf(buf, sizeof buf, "first change at offset %zu (word at %zu = 0x%016llx)", i, at,
                    static_cast<unsigned long long>(w));
      return buf;
    }
  }
  return "unchanged";
}

TEST(CheckpointFuzz, RawCorruptionIsRefused) {
  TempDir dir("checkpoint");
  const std::vector<Seed> all = seeds(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_GT(all[0].springs, 0u);
  const std::string path = dir.file("mutated.bin");
  Rng rng(kSeed);
  Tally t;
  for (int k = 0; k < kRawMutations; ++k) {
    const Seed& seed = rng.pick(all);
    std::string bytes;
    if (rng.chance(0.2)) {
      bytes = seed.bytes.substr(0, rng.below(seed.bytes.size()));  // truncation
    } else {
      bytes = mutate_body(seed.bytes.substr(0, seed.bytes.size() - 8), seed, rng) +
              seed.bytes.substr(seed.bytes.size() - 8);  // stale checksum
      if (rng.chance(0.2)) bytes = mutate_bytes(bytes, rng);
    }
    if (bytes == seed.bytes) {
      ++t.skipped;  // the edit happened to change nothing
      continue;
    }
    read_once(path, bytes, true, t, seed.name + ": " + describe_edit(seed.bytes, bytes));
  }
  t.print("read_checkpoint raw");
  EXPECT_EQ(t.violations, 0);
}

TEST(CheckpointFuzz, ResealedCorruptionIsRefusedOrReadNeverCrashes) {
  TempDir dir("checkpoint-sealed");
  const std::vector<Seed> all = seeds(dir);
  ASSERT_EQ(all.size(), 2u);
  const std::string path = dir.file("mutated.bin");
  Rng rng(kSeed + 1);
  Tally t;
  for (int k = 0; k < kResealedMutations; ++k) {
    const Seed& seed = rng.pick(all);
    const std::string body = seed.bytes.substr(0, seed.bytes.size() - 8);
    std::string mutated =
        rng.chance(0.15) ? body.substr(0, rng.below(body.size())) : mutate_body(body, seed, rng);
    const std::string bytes = seal(mutated);
    read_once(path, bytes, false, t, seed.name + ", resealed: " + describe_edit(body, mutated));
  }
  t.print("read_checkpoint resealed");
  EXPECT_EQ(t.violations, 0);
}

// ---- Findings: exact inputs the fuzzer turned up, kept failing until the engine is fixed ----

// Reader::need() computes sizeof(T) * n and pos + k in 64 bits without an overflow check: a
// count whose byte size wraps to a small number passes need(), and vector::resize(n) then
// throws std::length_error (not std::runtime_error naming the file). Nothing is allocated
// (resize refuses n above max_size), so there is no terabyte allocation, but the error kind
// is wrong: the worker reports an internal error instead of a corrupt checkpoint.
// The file is the hand-made 64-grain checkpoint with one word replaced and the checksum
// recomputed.
TEST(CheckpointFinding, WrappingCountsThrowRuntimeError) {
  TempDir dir("checkpoint-finding");
  const System sys = small_system();
  CheckpointMeta meta;
  meta.dt = 1e-9;
  meta.job_json = "{}";
  const std::string good = dir.file("good.bin");
  write_checkpoint(good, sys, meta);
  const std::size_t springs = read_checkpoint(good).pending_springs.size();
  const std::string body = [&] {
    const std::string b = read_file(good);
    return b.substr(0, b.size() - 8);
  }();
  struct Case {
    const char* what;
    std::size_t offset;
    std::uint64_t value;
  };
  const Case cases[] = {{"N = 2^61 (24 N wraps to 0)", kOffN, 1ull << 61},
                        {"job length = 2^64 - 77 (pos + length wraps to 0)", kOffJsonLen,
                         0ull - static_cast<std::uint64_t>(kOffJsonLen + 8)},
                        {"spring count = 2^62 (32 n wraps to 0)",
                         body.size() - 8 - kSpringRecordBytes * springs, 1ull << 62}};
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.what) + " at offset " + std::to_string(c.offset));
    std::string b = body;
    put_u64(b, c.offset, c.value);
    const std::string path = dir.file("bad.bin");
    write_file(path, seal(b));
    try {
      (void)read_checkpoint(path);
      ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw " << exception_text(e);
    }
  }
}

}  // namespace
}  // namespace jamlab::fuzz
