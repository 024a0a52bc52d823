// jamlab-worker as a user runs it: exit codes, result.json for every outcome, and `analyze`
// reproducing the measurements of result.json exactly from the files the run left.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "temp_dir.hpp"

namespace jamlab {
namespace {

std::string worker() {
  const char* bin = std::getenv("JAMLAB_BIN");
  return std::string(bin ? bin : JAMLAB_BIN_DIR) + "/jamlab-worker";
}

int run(const std::string& args, const std::string& log) {
  const int status = std::system((worker() + " " + args + " >" + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

void write_job(const std::string& path, const nlohmann::json& j) {
  std::ofstream(path) << j.dump();
}

nlohmann::json small_job() {
  return {{"scene", {{"material", "silicone_droplets"}, {"n", 200}, {"seed", 2}}},
          {"protocol",
           {{"phi", 0.68}, {"rate", 0.03}, {"relax", {{"window", 500}, {"max_steps", 5000}}}}}};
}

TEST(WorkerCli, SuccessfulRunWritesEveryFileAndAnalyzeReproducesIt) {
  test::TempDir dir;
  write_job(dir / "job.json", small_job());
  ASSERT_EQ(run("run " + dir / "job.json" + " --out " + dir / "out", dir / "log"), 0)
      << test::slurp(dir / "log");
  for (const char* f : {"result.json", "final.extxyz", "contacts.csv", "thermo.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("out/") + f))) << f;
  const nlohmann::json r = read_json(dir / "out/result.json");
  EXPECT_TRUE(r["status"] == "converged" || r["status"] == "not_converged");
  EXPECT_EQ(r["job"]["scene"]["n"], 200);
  EXPECT_GT(r["pressure"].get<double>(), 0);
  EXPECT_EQ(r["pressure"], r["measurements"]["stress"]["pressure"]);
  // The process time holds the run and what follows it (measurements, files).
  EXPECT_GT(r["wall_time"].get<double>(), 0);
  EXPECT_GE(r["process_wall_time"].get<double>(), r["wall_time"].get<double>());
  ASSERT_EQ(run("analyze " + dir / "out", dir / "analysis.json"), 0);
  std::ifstream in(dir / "analysis.json");
  const nlohmann::json again = nlohmann::json::parse(in);
  EXPECT_EQ(again, r["measurements"]);
}

TEST(WorkerCli, BadInputExitsTwoAndNamesTheField) {
  test::TempDir dir;
  nlohmann::json j = small_job();
  j["scene"]["radius"] = -1e-6;
  write_job(dir / "job.json", j);
  EXPECT_EQ(run("run " + dir / "job.json" + " --out " + dir / "out", dir / "log"), 2);
  const nlohmann::json r = read_json(dir / "out/result.json");
  EXPECT_EQ(r["status"], "error");
  EXPECT_EQ(r["field"], "scene.radius");
  EXPECT_NE(test::slurp(dir / "log").find("scene.radius"), std::string::npos);
  std::ofstream(dir / "broken.json") << "{\"scene\": ";
  EXPECT_EQ(run("run " + dir / "broken.json" + " --out " + dir / "out2", dir / "log"), 2);
  EXPECT_EQ(run("validate " + dir / "job.json", dir / "log"), 2);
}

TEST(WorkerCli, UnstableRunExitsThreeAndWritesNoPacking) {
  test::TempDir dir;
  nlohmann::json j = small_job();
  j["protocol"]["dt_fraction"] = 1.0;
  write_job(dir / "job.json", j);
  EXPECT_EQ(run("run " + dir / "job.json" + " --out " + dir / "out", dir / "log"), 3);
  const nlohmann::json r = read_json(dir / "out/result.json");
  EXPECT_EQ(r["status"], "unstable");
  EXPECT_FALSE(r.contains("pressure"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/final.extxyz"));
  EXPECT_NE(r["message"].get<std::string>().find("dt_fraction"), std::string::npos);
}

}  // namespace
}  // namespace jamlab
