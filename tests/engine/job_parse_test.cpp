// Bad jobs are refused with a message that names the field and the value.
#include <gtest/gtest.h>

#include "contract/worker_errors.hpp"
#include "core/job.hpp"

namespace jamlab {
namespace {

nlohmann::json good() {
  return {{"scene", {{"material", "glass_beads"}, {"n", 100}}},
          {"protocol", {{"phi", 0.6}, {"rate", 20}}}};
}

// Applies `edit` to a good job and expects an InputError on `field` mentioning `value`.
void expect_refused(const std::function<void(nlohmann::json&)>& edit, const std::string& field,
                    const std::string& value) {
  nlohmann::json j = good();
  edit(j);
  try {
    parse_job(j);
    FAIL() << "accepted " << j.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}

TEST(JobParse, GoodJobGetsThePaperDefaults) {
  const JobSpec j = parse_job(good());
  EXPECT_EQ(j.scene.force_law, ForceLawKind::kHertzMindlin);
  EXPECT_DOUBLE_EQ(j.scene.radius, 1e-4);
  EXPECT_DOUBLE_EQ(j.scene.shear_modulus, 29e9);
  EXPECT_DOUBLE_EQ(j.scene.friction, 0.3);
  EXPECT_DOUBLE_EQ(j.protocol.phi_start, 0.2);
  // The resolved job parses back to the same job.
  const JobSpec again = parse_job(j.resolved());
  EXPECT_EQ(again.resolved(), j.resolved());
}

TEST(JobParse, RangeErrorsNameFieldAndValue) {
  expect_refused([](auto& j) { j["scene"]["radius"] = -1e-4; }, "scene.radius", "-0.0001");
  expect_refused([](auto& j) { j["protocol"]["phi"] = 0.75; }, "protocol.phi", "0.75");
  expect_refused([](auto& j) { j["protocol"]["phi"] = 0; }, "protocol.phi", "0");
  expect_refused([](auto& j) { j["scene"]["friction"] = -0.1; }, "scene.friction", "-0.1");
  expect_refused([](auto& j) { j["scene"]["n"] = 0; }, "scene.n", "0");
  expect_refused([](auto& j) { j["protocol"]["rate"] = 0; }, "protocol.rate", "0");
  expect_refused([](auto& j) { j["protocol"]["dt_fraction"] = -1; }, "protocol.dt_fraction", "-1");
  expect_refused([](auto& j) { j["scene"]["poisson_ratio"] = 0.5; }, "scene.poisson_ratio", "0.5");
  expect_refused([](auto& j) { j["protocol"]["phi_start"] = 0.5; }, "protocol.phi_start", "0.5");
  expect_refused([](auto& j) { j["protocol"]["phi"] = 0.1; }, "protocol.phi", "0.1");
}

// One run tells the user every problem of the job, not one per attempt; the first names the
// field, and a problem caused only by another one (a scale computed from a bad radius) is not
// reported on top of it.
TEST(JobParse, EveryProblemIsReportedOnceWithItsPath) {
  nlohmann::json j = good();
  j["scene"]["radius"] = -1;
  j["scene"]["colour"] = "red";
  j["protocol"]["phi"] = 0.8;
  j["protocol"]["relax"] = {{"window", "long"}};
  try {
    parse_job(j);
    FAIL() << "accepted " << j.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "scene.radius");
    EXPECT_EQ(std::string(e.what()),
              "scene.radius: must lie in (0, inf), got -1; scene.colour: unknown field (value "
              "\"red\"; known here: damping, density, force_law, friction, material, n, "
              "poisson_ratio, polydispersity, radius, rotational_damping, seed, shear_modulus); "
              "protocol.phi: must lie in (0, 0.74), got 0.8; protocol.relax.window: must be an "
              "integer, got \"long\"");
  }
}

TEST(JobParse, TypeAndKeyErrorsNameTheField) {
  expect_refused([](auto& j) { j["scene"]["n"] = "many"; }, "scene.n", "\"many\"");
  expect_refused([](auto& j) { j["scene"]["n"] = 10.5; }, "scene.n", "10.5");
  expect_refused([](auto& j) { j["scene"]["colour"] = "red"; }, "scene.colour", "unknown field");
  expect_refused([](auto& j) { j["protocol"].erase("rate"); }, "protocol.rate", "required");
  expect_refused([](auto& j) { j["scene"]["friction"] = "lots"; }, "scene.friction", "\"lots\"");
  expect_refused([](auto& j) { j["scene"]["force_law"] = "lj"; }, "scene.force_law", "\"lj\"");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"window", 0}};
      },
      "protocol.relax.window", "0");
  expect_refused(
      [](auto& j) {
        j["protocol"]["checkpoint_phi"] = {0.5, "x"};
      },
      "protocol.checkpoint_phi[1]", "\"x\"");
  expect_refused(
      [](auto& j) {
        j["protocol"]["start"] = {{"kind", "checkpoint"}, {"path", "/nope"}};
      },
      "protocol.start.path", "/nope");
  expect_refused([](auto& j) { j.erase("scene"); }, "scene", "required");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"method", "fire"}};
      },
      "protocol.relax.method", "frictional");
  expect_refused(
      [](auto& j) {
        j["scene"]["friction"] = 0;
        j["protocol"]["relax"] = {{"method", "fire"}, {"stop_on_creep", true}};
      },
      "protocol.relax.stop_on_creep", "damped_md");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"stop_on_creep", "yes"}};
      },
      "protocol.relax.stop_on_creep", "yes");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"certain_tolerance", 2}};
      },
      "protocol.relax.certain_tolerance", "2");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"certain_horizon", 3}};
      },
      "protocol.relax.certain_horizon", "stop_when_certain");
  expect_refused(
      [](auto& j) {
        j["scene"]["friction"] = 0;
        j["protocol"]["relax"] = {
            {"method", "fire"}, {"stop_when_certain", true}, {"certain_horizon", 3}};
      },
      "protocol.relax.certain_horizon", "damped_md");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"stop_when_certain", true}, {"certain_horizon", -1}};
      },
      "protocol.relax.certain_horizon", "-1");
  for (int bad : {0, 20})
    expect_refused(
        [bad](auto& j) {
          j["protocol"]["relax"] = {{"dt_fraction", bad}};
        },
        "protocol.relax.dt_fraction", std::to_string(bad));
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"dt_after", 5000}};
      },
      "protocol.relax.dt_after", "dt_fraction");
  expect_refused(
      [](auto& j) {
        j["scene"]["friction"] = 0;
        j["protocol"]["relax"] = {{"method", "fire"}, {"dt_fraction", 0.1}, {"dt_after", 5000}};
      },
      "protocol.relax.dt_after", "damped_md");
  expect_refused(
      [](auto& j) {
        j["protocol"]["relax"] = {{"dt_fraction", 0.1}, {"dt_after", -1}};
      },
      "protocol.relax.dt_after", "-1");
  expect_refused([](auto& j) { j["scene"]["n"] = 100000000; }, "scene.n", "GB");
}

TEST(JobParse, FrictionInfinityAndEmulsionRules) {
  nlohmann::json j = good();
  j["scene"]["friction"] = "infinity";
  EXPECT_TRUE(std::isinf(parse_job(j).scene.friction));
  expect_refused(
      [](auto& j) {
        j["scene"] = {{"material", "silicone_droplets"}, {"n", 10}, {"friction", 0.3}};
      },
      "scene.friction", "0.3");
  expect_refused(
      [](auto& j) {
        j["scene"] = {{"material", "silicone_droplets"}, {"n", 10}, {"shear_modulus", 1e9}};
      },
      "scene.shear_modulus", "unknown field");
  expect_refused(
      [](auto& j) {
        j["scene"] = {{"force_law", "emulsion_linear"}, {"n", 10}};
      },
      "scene.radius", "required");
}

TEST(JobParse, IntegersWrittenAsFloatsAreTheSame) {
  nlohmann::json a = good(), b = good();
  b["scene"]["n"] = 100.0;
  EXPECT_EQ(parse_job(a).resolved(), parse_job(b).resolved());
}

}  // namespace
}  // namespace jamlab
