// The compression rate's three units against their closed forms, and a whole run in each unit
// against the number of steps its schedule needs to reach the target box.
#include "core/compression_rate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "contract/worker_errors.hpp"
#include "core/job.hpp"
#include "core/run_job.hpp"
#include "core/scene_physics.hpp"
#include "temp_dir.hpp"

namespace jamlab {
namespace {

constexpr double kTref = 5.25e-8;  // glass beads, R = 0.1 mm [s]
constexpr double kRadius = 1e-4;   // [m]

TEST(CompressionRate, EdgeSpeedShrinksTheEdgeLinearly) {
  const CompressionRate r(RateUnit::kEdgeSpeed, 20, kTref, kRadius);
  const double dt = 1e-9, l0 = 3e-3;
  EXPECT_DOUBLE_EQ(r.edge_at(l0, 100, 100, dt), l0);
  EXPECT_DOUBLE_EQ(r.edge_at(l0, 100, 1100, dt), l0 - 20 * 1000 * dt);
  const RateReadings at = r.at_edge(2e-3);
  EXPECT_DOUBLE_EQ(at.edge_speed, 20);
  EXPECT_DOUBLE_EQ(at.strain_rate, 20 / 2e-3);
  EXPECT_DOUBLE_EQ(at.dimensionless, 20 * kTref / (2 * kRadius));
}

TEST(CompressionRate, StrainRateShrinksTheEdgeExponentially) {
  const double eps = 200, dt = 1e-9, l0 = 3e-3;
  const CompressionRate r(RateUnit::kStrainRate, eps, kTref, kRadius);
  // -(dL/dt) / L is the same at every edge: L(k) / L(k - 1) is constant.
  const double ratio_early = r.edge_at(l0, 0, 11, dt) / r.edge_at(l0, 0, 10, dt);
  const double ratio_late = r.edge_at(l0, 0, 100001, dt) / r.edge_at(l0, 0, 100000, dt);
  EXPECT_NEAR(ratio_early, ratio_late, 1e-15);
  EXPECT_NEAR(r.edge_at(l0, 0, 1000000, dt), l0 * std::exp(-eps * 1e-3), 1e-12 * l0);
  const RateReadings at = r.at_edge(2e-3);
  EXPECT_DOUBLE_EQ(at.strain_rate, eps);
  EXPECT_DOUBLE_EQ(at.edge_speed, eps * 2e-3);
  EXPECT_DOUBLE_EQ(at.dimensionless, eps * 2e-3 * kTref / (2 * kRadius));
}

TEST(CompressionRate, DimensionlessRateMovesTheEdgeOneDiameterPerTrefOverG) {
  const double g = 1e-3;
  const CompressionRate r(RateUnit::kDimensionless, g, kTref, kRadius);
  const double dt = 0.1 * kTref;
  const long long steps = 10000;  // 1000 t_ref: the edge moves g * 1000 diameters
  EXPECT_NEAR(3e-3 - r.edge_at(3e-3, 0, steps, dt), g * 1000 * 2 * kRadius, 1e-15);
  EXPECT_DOUBLE_EQ(r.at_edge(2e-3).dimensionless, g);
  EXPECT_DOUBLE_EQ(r.at_edge(2e-3).edge_speed, g * 2 * kRadius / kTref);
}

TEST(CompressionRate, UnitNamesRoundTripAndAnUnknownOneIsRefused) {
  for (RateUnit u : {RateUnit::kEdgeSpeed, RateUnit::kStrainRate, RateUnit::kDimensionless})
    EXPECT_EQ(parse_rate_unit(rate_unit_name(u)), u);
  EXPECT_THROW(parse_rate_unit("mm/s"), std::invalid_argument);
}

nlohmann::json grains(const std::string& unit, double rate) {
  return {{"scene", {{"material", "glass_beads"}, {"n", 200}, {"seed", 3}, {"friction", 0.3}}},
          {"protocol",
           {{"phi", 0.45},
            {"rate", rate},
            {"rate_unit", unit},
            {"relax", {{"window", 200}, {"max_steps", 400}}}}}};
}

// The compression takes the number of steps the closed form says: the first k with
// L(k) <= L_target, L(k) = L0 - v dt k or L0 exp(-eps dt k).
TEST(CompressionRate, AWholeRunCompressesInTheStepsItsUnitImplies) {
  test::TempDir dir;
  const JobSpec probe = parse_job(grains("m/s", 1));
  const double t_ref = reference_time(probe.scene);
  const double dt = time_step(probe.scene, probe.protocol);
  const double solid = 200 * 4.0 / 3.0 * M_PI * std::pow(probe.scene.radius, 3);
  const double l0 = std::cbrt(solid / 0.2), lt = std::cbrt(solid / 0.45);
  const double g = 0.02;
  const double speed = g * 2 * probe.scene.radius / t_ref;
  const double eps = speed / lt;
  struct Case {
    std::string unit;
    double rate;
    double expected_steps;
  };
  for (const Case& c : {Case{"dimensionless", g, (l0 - lt) / (speed * dt)},
                        Case{"m/s", speed, (l0 - lt) / (speed * dt)},
                        Case{"1/s", eps, std::log(l0 / lt) / (eps * dt)}}) {
    const JobSpec job = parse_job(grains(c.unit, c.rate));
    const RunOutcome out = run_job(job, dir / c.unit.substr(0, 1));
    ASSERT_NE(out.status, contract::ResultStatus::unstable) << c.unit << ": " << out.message;
    EXPECT_NEAR(static_cast<double>(out.compression_steps), std::ceil(c.expected_steps), 1.0)
        << c.unit;
    EXPECT_NEAR(out.phi, 0.45, 1e-12) << c.unit;
    // Every unit reports the same rate at the target edge, whichever it was given in.
    EXPECT_NEAR(out.rate.dimensionless, g, 1e-9 * g) << c.unit;
    EXPECT_NEAR(out.rate.strain_rate, eps, 1e-9 * eps) << c.unit;
  }
}

TEST(CompressionRate, JobRefusesAnUnknownUnitNamingTheField) {
  try {
    parse_job(grains("km/h", 1));
    FAIL() << "accepted an unknown unit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("protocol.rate_unit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("km/h"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// A speed chosen so that the schedule lands on the target edge at step K, up to rounding:
// the compression takes K steps, not K + 1 with a clamped last one.
TEST(CompressionRate, AScheduleThatLandsOnTheTargetTakesExactlyItsSteps) {
  test::TempDir dir;
  const JobSpec probe = parse_job(grains("m/s", 1));
  const double dt = time_step(probe.scene, probe.protocol);
  const double solid = 200 * 4.0 / 3.0 * M_PI * std::pow(probe.scene.radius, 3);
  const double l0 = std::cbrt(solid / 0.2), lt = std::cbrt(solid / 0.45);
  for (long long k : {997LL, 1000LL, 1001LL, 1024LL, 1331LL}) {
    const double speed = (l0 - lt) / (dt * static_cast<double>(k));
    const RunOutcome out = run_job(parse_job(grains("m/s", speed)), dir / std::to_string(k));
    ASSERT_NE(out.status, contract::ResultStatus::unstable) << out.message;
    EXPECT_EQ(out.compression_steps, k) << "speed " << speed;
  }
}

}  // namespace
}  // namespace jamlab
