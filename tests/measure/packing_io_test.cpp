#include "measure/packing_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>

#include "lattices.hpp"

namespace jamlab::measure {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  // The pid keeps parallel ctest processes apart.
  const fs::path dir =
      fs::temp_directory_path() / ("jamlab_measure_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

void expect_same(const Vec& a, const Vec& b, const std::string& what) {
  for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(a[k]), bits(b[k])) << what << "[" << k << "]";
}

void expect_same(const Packing& a, const Packing& b) {
  EXPECT_EQ(bits(a.box), bits(b.box));
  EXPECT_EQ(bits(a.friction), bits(b.friction));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.velocity.size(), b.velocity.size());
  ASSERT_EQ(a.mass.size(), b.mass.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_same(a.position[i], b.position[i], "position");
    EXPECT_EQ(bits(a.radius[i]), bits(b.radius[i]));
    if (!a.velocity.empty()) expect_same(a.velocity[i], b.velocity[i], "velocity");
    if (!a.mass.empty()) {
      EXPECT_EQ(bits(a.mass[i]), bits(b.mass[i]));
    }
  }
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const Contact& x = a.contacts[k];
    const Contact& y = b.contacts[k];
    EXPECT_EQ(x.i, y.i);
    EXPECT_EQ(x.j, y.j);
    expect_same(x.branch, y.branch, "branch");
    EXPECT_EQ(bits(x.overlap), bits(y.overlap));
    expect_same(x.fn, y.fn, "fn");
    expect_same(x.ft, y.ft, "ft");
  }
}

// Awkward doubles: random mantissas over many decades, signed zero, subnormals, 0.1.
Packing random_packing(std::uint64_t seed, double friction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> decade(-30, 5);
  auto awkward = [&] { return (u(rng) - 0.5) * std::pow(10.0, decade(rng)); };
  Packing p;
  p.box = 0.1 * std::sqrt(2.0);
  p.friction = friction;
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    p.position.push_back({u(rng) * p.box, u(rng) * p.box, u(rng) * p.box});
    p.radius.push_back(1e-3 * (1 + u(rng)));
    p.mass.push_back(1e-6 * u(rng));
    p.velocity.push_back({awkward(), -0.0, 4.9406564584124654e-324});
  }
  p.velocity[0] = {0.1, 1e300, -1e-300};
  for (int k = 0; k < 150; ++k) {
    Contact c;
    c.i = k % n;
    c.j = (k * 7 + 1) % n;
    if (c.j == c.i) c.j = (c.i + 1) % n;
    c.branch = {awkward(), awkward(), awkward()};
    c.overlap = std::abs(awkward());
    c.fn = {awkward(), awkward(), awkward()};
    c.ft = {awkward(), 0.0, -0.0};
    p.contacts.push_back(c);
  }
  return p;
}

TEST(PackingIo, RoundTripIsBitIdentical) {
  const fs::path dir = temp_dir("roundtrip");
  for (double friction : {0.0, 0.3, static_cast<double>(INFINITY)}) {
    const Packing p = random_packing(42, friction);
    ExtxyzExtras extras;
    extras.step = 1234567890123;
    extras.time = 1.0 / 3.0;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < p.size(); ++i) {
      extras.omega.push_back({u(rng), u(rng), u(rng)});
      extras.force.push_back({u(rng) * 1e-9, u(rng), u(rng) * 1e9});
    }
    write_extxyz((dir / "final.extxyz").string(), p, extras);
    write_contacts_csv((dir / "contacts.csv").string(), p);
    EXPECT_FALSE(fs::exists(dir / "final.extxyz.tmp"));
    ExtxyzFile back = read_extxyz((dir / "final.extxyz").string());
    read_contacts_csv((dir / "contacts.csv").string(), back.packing);
    expect_same(p, back.packing);
    EXPECT_EQ(back.extras.step, extras.step);
    EXPECT_EQ(bits(back.extras.time), bits(extras.time));
    ASSERT_EQ(back.extras.omega.size(), p.size());
    ASSERT_EQ(back.extras.force.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      expect_same(back.extras.omega[i], extras.omega[i], "omega");
      expect_same(back.extras.force[i], extras.force[i], "force");
    }
  }
  fs::remove_all(dir);
}

TEST(PackingIo, HeaderIsOvitoExtendedXyz) {
  const fs::path dir = temp_dir("header");
  Packing p = testing::simple_cubic(2, 0.5, 0.125, 1.0);
  p.velocity.assign(p.size(), Vec{0, 0, 0});
  p.mass.assign(p.size(), 1.0);
  p.friction = INFINITY;
  ExtxyzExtras extras;
  extras.step = 7;
  extras.time = 0.25;
  extras.omega.assign(p.size(), Vec{0, 0, 0});
  extras.force.assign(p.size(), Vec{0, 0, 0});
  write_extxyz((dir / "f.extxyz").string(), p, extras);
  std::ifstream in(dir / "f.extxyz");
  std::string l1, l2, l3;
  std::getline(in, l1);
  std::getline(in, l2);
  std::getline(in, l3);
  EXPECT_EQ(l1, "8");
  EXPECT_EQ(l2,
            "Lattice=\"1 0.0 0.0 0.0 1 0.0 0.0 0.0 1\" "
            "Properties=id:I:1:pos:R:3:radius:R:1:mass:R:1:velo:R:3:omega:R:3:force:R:3 "
            "pbc=\"T T T\" Time=0.25 step=7 friction=inf");
  EXPECT_EQ(l3, "0 0.25 0.25 0.25 0.375 1 0 0 0 0 0 0 0 0 0");
  fs::remove_all(dir);
}

TEST(PackingIo, MissingVelocitiesStayMissing) {
  const fs::path dir = temp_dir("novelo");
  const Packing p = testing::fcc(2, 1e-3, 1e-6, 1.0);
  write_extxyz((dir / "f.extxyz").string(), p);
  const ExtxyzFile back = read_extxyz((dir / "f.extxyz").string());
  EXPECT_TRUE(back.packing.velocity.empty());
  EXPECT_TRUE(back.packing.mass.empty());
  EXPECT_TRUE(back.extras.omega.empty());
  EXPECT_EQ(back.packing.size(), p.size());
  fs::remove_all(dir);
}

// Writes `text`, expects a FileFormatError at `line` whose message contains `needle`.
void expect_malformed(const std::string& text, long line, const std::string& needle,
                      bool contacts = false) {
  const fs::path dir = temp_dir("bad");
  const std::string path = (dir / (contacts ? "c.csv" : "f.extxyz")).string();
  std::ofstream(path) << text;
  try {
    if (contacts) {
      Packing p = testing::simple_cubic(2, 1.0, 0.01, 1.0);
      read_contacts_csv(path, p);
    } else {
      read_extxyz(path);
    }
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const FileFormatError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line)), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

const std::string kHeader =
    "Lattice=\"2 0.0 0.0 0.0 2 0.0 0.0 0.0 2\" Properties=id:I:1:pos:R:3:radius:R:1 "
    "pbc=\"T T T\" Time=0 step=0 friction=0\n";

TEST(PackingIo, MalformedExtxyzNamesLineAndProblem) {
  expect_malformed("", 0, "empty file");
  expect_malformed("two\n", 1, "'two' is not an integer");
  expect_malformed("1\n" + kHeader + "0 0.5 0.5 x 0.1\n", 3, "pos: 'x' is not a number");
  expect_malformed("1\n" + kHeader + "0 0.5 0.5 0.5\n", 3, "expected 5 fields, found 4");
  expect_malformed("2\n" + kHeader + "0 0.5 0.5 0.5 0.1\n", 3, "file ends after 1 of 2");
  expect_malformed("1\n" + kHeader + "3 0.5 0.5 0.5 0.1\n", 3, "id 3 where 0");
  expect_malformed("1\n" + kHeader + "0 0.5 0.5 0.5 0.1\n1 1 1 1 1\n", 4, "only one frame");
  expect_malformed(
      "1\nLattice=\"2 0.0 0.0 0.0 3 0.0 0.0 0.0 2\" Properties=id:I:1:pos:R:3:radius:R:1 "
      "pbc=\"T T T\" Time=0 step=0 friction=0\n",
      2, "cubic");
  expect_malformed(
      "1\nLattice=\"2 0.0 0.0 0.0 2 0.0 0.0 0.0 2\" Properties=id:I:1:pos:R:3 "
      "pbc=\"T T T\" Time=0 step=0 friction=0\n",
      2, "radius missing");
  expect_malformed(
      "1\nLattice=\"2 0.0 0.0 0.0 2 0.0 0.0 0.0 2\" "
      "Properties=id:I:1:pos:R:3:radius:R:1:spin:R:3 pbc=\"T T T\" Time=0 step=0 "
      "friction=0\n",
      2, "unknown column 'spin'");
  expect_malformed(
      "1\nLattice=\"2 0.0 0.0 0.0 2 0.0 0.0 0.0 2\" Properties=id:I:1:pos:R:3:radius:R:1 "
      "pbc=\"T T T\" Time=0 step=0\n",
      2, "missing friction=");
  expect_malformed(
      "1\nLattice=\"2 0.0 0.0 0.0 2 0.0 0.0 0.0 2\" Properties=id:I:1:pos:R:3:radius:R:1 "
      "pbc=\"T T T\" Time=0 step=0 friction=-1\n",
      2, "friction must be >= 0");
}

TEST(PackingIo, MalformedContactsNameLineAndProblem) {
  const std::string header =
      "i,j,branch_x,branch_y,branch_z,overlap,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z\n";
  expect_malformed("i,j\n", 1, "header must be", true);
  expect_malformed(header + "0,1,1,0,0,0.01,1,0,0,0,0,0\n0,1,1,0\n", 3, "expected 12", true);
  expect_malformed(header + "0,9,1,0,0,0.01,1,0,0,0,0,0\n", 2, "joins particles 0 and 9", true);
  expect_malformed(header + "0,1,1,0,0,0.01,1,0,0,0,0,1e\n", 2, "ft_z: '1e'", true);
  expect_malformed(header + "0,1,1,0,0,,1,0,0,0,0,0\n", 2, "overlap: ''", true);
}

TEST(PackingIo, UnreadableFileNamesPath) {
  try {
    read_extxyz("/nonexistent/final.extxyz");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/final.extxyz"), std::string::npos);
  }
}

}  // namespace
}  // namespace jamlab::measure
