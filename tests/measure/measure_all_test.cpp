#include "measure/measure_all.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "contract/worker_errors.hpp"
#include "lattices.hpp"
#include "measure/analyze_command.hpp"
#include "measure/packing_io.hpp"

namespace jamlab::measure {
namespace {

namespace fs = std::filesystem;

// A disordered frictional packing: jittered FCC, forces of random size along the branches,
// tangential forces inside the Coulomb cone, some at it.
Packing disordered_packing() {
  Packing p = testing::fcc(4, 1e-3, 2e-6, 1.0);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  std::gamma_distribution<double> law(1.5, 1 / 1.5);
  p.friction = 0.5;
  for (auto& x : p.position) {
    for (double& c : x) c += 1e-5 * (u(rng) - 0.5);
  }
  for (auto& c : p.contacts) {
    const double f = law(rng);
    for (double& x : c.fn) x *= f;
    const double fraction = u(rng) < 0.2 ? 1.0 : u(rng);
    c.ft = {0, 0.5 * f * fraction, 0};
  }
  p.velocity.assign(p.size(), Vec{1e-6, -2e-6, 0});
  p.mass.assign(p.size(), 3e-9);
  return p;
}

TEST(MeasureAll, ReportsEveryQuantity) {
  MeasureSettings settings;
  settings.per_particle_stress = true;
  const nlohmann::json j = measure_all(disordered_packing(), settings);
  for (const char* key :
       {"particles", "box", "phi", "friction", "stress", "coordination", "contact_numbers",
        "forces", "participation", "plasticity", "rdf", "settings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["particles"], 256);
  EXPECT_DOUBLE_EQ(j["coordination"]["z"].get<double>(), 12.0);
  EXPECT_FALSE(j["forces"]["tangential"].is_null());
  EXPECT_FALSE(j["forces"]["normal"]["fit"].is_null());
  EXPECT_FALSE(j["stress"]["kinetic_pressure"].is_null());
  EXPECT_EQ(j["stress"]["per_particle_pressure"].size(), 256u);
  EXPECT_GT(j["plasticity"]["sliding_fraction"].get<double>(), 0.1);
  EXPECT_EQ(j["rdf"]["edges"].size(), j["rdf"]["values"].size() + 1);
  EXPECT_EQ(j["settings"], to_json(settings));
}

TEST(MeasureAll, FrictionlessLeavesFrictionalPartsNull) {
  const nlohmann::json j = measure_all(testing::simple_cubic(3, 1e-3, 1e-6, 1.0), {});
  EXPECT_TRUE(j["forces"]["tangential"].is_null());
  EXPECT_TRUE(j["plasticity"].is_null());
  EXPECT_TRUE(j["stress"]["kinetic_tensor"].is_null());
  EXPECT_FALSE(j["stress"].contains("per_particle_pressure"));
}

TEST(MeasureAll, InfiniteFrictionIsWrittenAsString) {
  Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 1.0);
  p.friction = INFINITY;
  for (auto& c : p.contacts) c.ft = {0, 0, 0.2};
  const nlohmann::json j = measure_all(p, {});
  EXPECT_EQ(j["friction"], "inf");
  EXPECT_TRUE(j["plasticity"].is_null());
  EXPECT_FALSE(j["forces"]["tangential"].is_null());  // mu = inf is frictional
}

TEST(MeasureAll, RejectsInconsistentPacking) {
  Packing p = testing::simple_cubic(3, 1e-3, 1e-6, 1.0);
  p.contacts[0].j = 27;
  EXPECT_THROW(measure_all(p, {}), std::invalid_argument);
  p.contacts[0].j = 1;
  EXPECT_NO_THROW(measure_all(p, {}));
  p.position[3][1] = NAN;
  EXPECT_THROW(measure_all(p, {}), std::invalid_argument);
  p.position[3][1] = 0;
  p.radius.pop_back();
  EXPECT_THROW(measure_all(p, {}), std::invalid_argument);
}

fs::path run_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("jamlab_analyze_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The worker stores measure_all of its in-memory packing; analyze recomputes it from the
// files. Both must agree exactly, including after a JSON text round trip.
TEST(MeasureAll, RecomputedFromFilesIsIdentical) {
  const Packing p = disordered_packing();
  const fs::path dir = run_dir("same");
  write_extxyz((dir / "final.extxyz").string(), p, {});
  write_contacts_csv((dir / "contacts.csv").string(), p);
  ExtxyzFile back = read_extxyz((dir / "final.extxyz").string());
  read_contacts_csv((dir / "contacts.csv").string(), back.packing);
  const nlohmann::json original = measure_all(p, {});
  EXPECT_EQ(measure_all(back.packing, {}), original);
  EXPECT_EQ(measure_all(p, {}).dump(), original.dump());

  std::ostringstream out;
  EXPECT_EQ(run_analyze(dir.string(), "", out), 0);
  EXPECT_EQ(nlohmann::json::parse(out.str()), nlohmann::json::parse(original.dump()));
  fs::remove_all(dir);
}

TEST(Analyze, SettingsFromResultJsonThenFromFile) {
  const Packing p = disordered_packing();
  const fs::path dir = run_dir("settings");
  write_extxyz((dir / "final.extxyz").string(), p, {});
  write_contacts_csv((dir / "contacts.csv").string(), p);
  const nlohmann::json job_measure = {{"rdf", {{"dr", 0.02}}}};
  std::ofstream(dir / "result.json") << nlohmann::json{{"job", {{"measure", job_measure}}}}.dump();
  std::ostringstream from_result;
  run_analyze(dir.string(), "", from_result);
  EXPECT_EQ(nlohmann::json::parse(from_result.str()),
            measure_all(p, parse_measure_settings(job_measure)));

  const nlohmann::json file_measure = {{"forces", {{"linear_bins", 7}}}};
  std::ofstream(dir / "s.json") << file_measure.dump();
  std::ostringstream from_file;
  run_analyze(dir.string(), (dir / "s.json").string(), from_file);
  const auto j = nlohmann::json::parse(from_file.str());
  EXPECT_EQ(j["forces"]["normal"]["linear"]["counts"].size(), 7u);
  EXPECT_EQ(j["settings"]["rdf"]["dr"], 0.01);

  std::ofstream(dir / "bad.json") << R"({"rdf": {"dr": -1}})";
  std::ostringstream ignored;
  try {
    run_analyze(dir.string(), (dir / "bad.json").string(), ignored);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "measure.rdf.dr");
  }
  fs::remove_all(dir);
}

TEST(Analyze, MissingPackingNamesFile) {
  const fs::path dir = run_dir("missing");
  std::ostringstream out;
  try {
    run_analyze(dir.string(), "", out);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("final.extxyz"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jamlab::measure
