// Seeded mutation fuzzing of the packing readers (final.extxyz and contacts.csv).
//
// Invariant: a mutated file either reads, and then every position is finite and every radius
// finite and > 0, or the reader throws std::runtime_error (FileFormatError derives from it)
// whose message names the file. Nothing else may be thrown, nothing may crash or hang.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "fuzz_util.hpp"
#include "measure/number_text.hpp"
#include "measure/packing_io.hpp"

namespace jamlab::fuzz {
namespace {

using measure::Contact;
using measure::ExtxyzExtras;
using measure::Packing;

constexpr std::uint64_t kSeed = 8128;
const int kFileMutations = 5000 * fuzz_scale();
// A declared particle count in this range would make read_extxyz allocate 0.1 GB to many TB
// up front (it sizes its arrays from line 1 before reading the rows), which would thrash a
// shared machine; such inputs are counted as skipped and covered by the finding tests below
// with counts that fail fast instead.
constexpr double kSkipCountFrom = 1e6, kSkipCountTo = 1e14;

// Eight particles on a 2x2x2 lattice, touching neighbours along x, with every optional column.
Packing small_packing(ExtxyzExtras& extras) {
  Packing p;
  p.box = 4e-3;
  p.friction = 0.3;
  for (int k = 0; k < 8; ++k) {
    p.position.push_back(
        {1e-3 + 2e-3 * (k & 1), 1e-3 + 2e-3 * ((k >> 1) & 1), 1e-3 + 2e-3 * ((k >> 2) & 1)});
    p.radius.push_back(1.0001e-3 + 1e-7 * k);
    p.mass.push_back(8.4e-6 + 1e-8 * k);
    p.velocity.push_back({1e-3 * k, -2e-3, 0.5e-3});
    extras.omega.push_back({0.1, 0.2 * k, -0.3});
    extras.force.push_back({1e-4, 0, -1e-4 * k});
  }
  for (int k = 0; k < 8; k += 2) {
    Contact c;
    c.i = k;
    c.j = k + 1;
    c.branch = {-2e-3, 0, 0};
    c.overlap = 0.5 * (p.radius[k] + p.radius[k + 1] - 2e-3);
    c.fn = {-1e-3, 0, 0};
    c.ft = {0, 1e-5, -2e-5};
    p.contacts.push_back(c);
  }
  extras.step = 123456;
  extras.time = 1.5e-3;
  return p;
}

bool names_file(const std::string& what, const std::string& path) {
  return what.find(path) != std::string::npos;
}

// The count line of an extxyz text, when it is an integer.
bool huge_declared_count(const std::string& text) {
  const std::size_t nl = text.find('\n');
  const auto n = measure::parse_int(std::string_view(text).substr(0, nl));
  if (!n) return false;
  const double c = static_cast<double>(*n);
  return c >= kSkipCountFrom && c < kSkipCountTo;
}

std::string mutate_text(const std::string& base, char separator, Rng& rng) {
  std::string s = base;
  const int edits = 1 + static_cast<int>(rng.below(3));
  for (int e = 0; e < edits; ++e)
    s = rng.chance(0.5) ? mutate_lines(s, separator, rng) : mutate_bytes(s, rng);
  return s;
}

TEST(PackingIoFuzz, ExtxyzMutationsKeepTheInvariant) {
  TempDir dir("extxyz");
  ExtxyzExtras extras;
  const Packing packing = small_packing(extras);
  const std::string good = dir.file("final.extxyz");
  measure::write_extxyz(good, packing, extras);
  const std::string base = read_file(good);
  ASSERT_EQ(measure::read_extxyz(good).packing.size(), 8u);

  const std::string path = dir.file("mutated.extxyz");
  Rng rng(kSeed);
  Tally t;
  Tally insane;  // accepted, but with a non-finite position or a bad radius
  for (int k = 0; k < kFileMutations; ++k) {
    const std::string text = mutate_text(base, ' ', rng);
    if (huge_declared_count(text)) {
      ++t.skipped;
      continue;
    }
    write_file(path, text);
    ++t.executions;
    try {
      const measure::ExtxyzFile f = measure::read_extxyz(path);
      ++t.accepted;
      bool sane = true;
      for (const auto& x : f.packing.position)
        for (double c : x) sane = sane && std::isfinite(c);
      for (double r : f.packing.radius) sane = sane && std::isfinite(r) && r > 0;
      if (!sane) {
        insane.violation(
            "read_extxyz accepted a non-finite position or a radius <= 0 / non-finite: " +
            printable(text, 2000));
      }
    } catch (const std::runtime_error& e) {
      ++t.rejected;
      if (!names_file(e.what(), path))
        t.violation("message does not name the file: " + exception_text(e));
    } catch (const std::exception& e) {
      t.violation("threw " + exception_text(e) + " on " + printable(text, 2000));
    } catch (...) {
      t.violation("threw a non-std exception on " + printable(text, 2000));
    }
  }
  t.print("read_extxyz");
  insane.executions = t.accepted;
  insane.print("read_extxyz accepted insane");
  EXPECT_EQ(t.violations, 0);
  EXPECT_EQ(insane.violations, 0) << "accepted non-finite positions or radii <= 0";
}

TEST(PackingIoFuzz, ContactsCsvMutationsKeepTheInvariant) {
  TempDir dir("contacts");
  ExtxyzExtras extras;
  const Packing packing = small_packing(extras);
  const std::string good = dir.file("contacts.csv");
  measure::write_contacts_csv(good, packing);
  const std::string base = read_file(good);
  {
    Packing back = packing;
    measure::read_contacts_csv(good, back);
    ASSERT_EQ(back.contacts.size(), packing.contacts.size());
  }
  const std::string path = dir.file("mutated.csv");
  Rng rng(kSeed + 1);
  Tally t;
  long nonfinite = 0;
  for (int k = 0; k < kFileMutations; ++k) {
    const std::string text = mutate_text(base, ',', rng);
    write_file(path, text);
    ++t.executions;
    Packing p = packing;
    try {
      measure::read_contacts_csv(path, p);
      ++t.accepted;
      for (const Contact& c : p.contacts) {
        bool finite = std::isfinite(c.overlap);
        for (double x : c.branch) finite = finite && std::isfinite(x);
        for (double x : c.fn) finite = finite && std::isfinite(x);
        for (double x : c.ft) finite = finite && std::isfinite(x);
        if (!finite) ++nonfinite;  // reported, not an invariant of the brief
        if (c.i < 0 || c.j < 0 || c.i >= 8 || c.j >= 8 || c.i == c.j)
          t.violation("contact ends out of range accepted: " + printable(text, 2000));
      }
    } catch (const std::runtime_error& e) {
      ++t.rejected;
      if (!names_file(e.what(), path))
        t.violation("message does not name the file: " + exception_text(e));
    } catch (const std::exception& e) {
      t.violation("threw " + exception_text(e) + " on " + printable(text, 2000));
    } catch (...) {
      t.violation("threw a non-std exception on " + printable(text, 2000));
    }
  }
  t.print("read_contacts_csv");
  std::printf("[fuzz] read_contacts_csv accepted contacts with non-finite numbers: %ld\n",
              nonfinite);
  EXPECT_EQ(t.violations, 0);
}

// ---- Findings: exact inputs the fuzzer turned up, kept failing until the engine is fixed ----

std::string good_extxyz_text(const TempDir& dir) {
  ExtxyzExtras extras;
  const Packing packing = small_packing(extras);
  measure::write_extxyz(dir.file("good.extxyz"), packing, extras);
  return read_file(dir.file("good.extxyz"));
}

// Replaces the first field of particle row `row` (0-based) column `col` (0 = id) with `value`.
std::string with_row_field(std::string text, int row, int col, const std::string& value) {
  std::size_t pos = 0;
  for (int k = 0; k < row + 2; ++k) pos = text.find('\n', pos) + 1;
  for (int c = 0; c < col; ++c) pos = text.find(' ', pos) + 1;
  const std::size_t end = text.find_first_of(" \n", pos);
  text.replace(pos, end - pos, value);
  return text;
}

TEST(PackingIoFinding, ReadExtxyzRefusesNanPositionAndNonPositiveRadius) {
  TempDir dir("extxyz-finding");
  const std::string base = good_extxyz_text(dir);
  struct Case {
    int col;
    const char* value;
  };
  // Columns: 0 id, 1-3 pos, 4 radius.
  for (const Case c : {Case{1, "nan"}, Case{2, "inf"}, Case{3, "-inf"}, Case{4, "0"},
                       Case{4, "-1e-3"}, Case{4, "nan"}, Case{4, "inf"}}) {
    const std::string path = dir.file("bad.extxyz");
    write_file(path, with_row_field(base, 3, c.col, c.value));
    SCOPED_TRACE(std::string("row 3 column ") + std::to_string(c.col) + " = " + c.value);
    EXPECT_THROW(measure::read_extxyz(path), std::runtime_error);
  }
}

TEST(PackingIoFinding, ReadExtxyzHugeCountThrowsRuntimeErrorNamingTheFile) {
  TempDir dir("extxyz-count");
  const std::string base = good_extxyz_text(dir);
  const std::string rest = base.substr(base.find('\n'));
  // 1e15 particles: ~100 PB of arrays, bad_alloc at once; INT64_MAX: above vector::max_size,
  // length_error at once. Either should be a FileFormatError ("declares N particles but ...").
  for (const char* count : {"1000000000000000", "9223372036854775807"}) {
    SCOPED_TRACE(std::string("count line ") + count);
    const std::string path = dir.file("huge.extxyz");
    write_file(path, count + rest);
    try {
      (void)measure::read_extxyz(path);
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
