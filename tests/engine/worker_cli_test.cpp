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
  // The thread count is recorded: the force sums, and so the bits, depend on it.
  EXPECT_EQ(r["threads"], 1);
  ASSERT_EQ(run("run " + dir / "job.json" + " --out " + dir / "two" + " --threads 2", dir / "log"),
            0)
      << test::slurp(dir / "log");
  EXPECT_EQ(read_json(dir / "two/result.json")["threads"], 2);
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

namespace jamlab {
namespace {

// A two-particle start file; `line` replaces particle 1's line (3 + 1 in the file).
std::string two_particles(const std::string& second) {
  return "2\n"
         "Lattice=\"1e-3 0 0 0 1e-3 0 0 0 1e-3\" Properties=id:I:1:pos:R:3:velo:R:3:omega:R:3:"
         "radius:R:1 pbc=\"T T T\" Time=0 step=0 friction=0.3\n"
         "0 4e-4 5e-4 5e-4 0 0 0 0 0 0 1e-4\n" +
         second + "\n";
}

// Every broken start gets exit 2 and a result.json with status error that names the file, the
// line and the field; `validate` reads the start file and refuses it the same way.
TEST(WorkerCli, BrokenStartFilesExitTwoWithAnErrorResultNamingFileLineAndField) {
  struct Case {
    std::string what, second_line, says;
  };
  const std::vector<Case> cases = {
      {"90 % overlap", "1 4.2e-4 5e-4 5e-4 0 0 0 0 0 0 1e-4", "overlap by xi/R = 0.9"},
      {"NaN velocity", "1 6e-4 5e-4 5e-4 nan 0 0 0 0 0 1e-4", "velo: 'nan' is not finite"},
      {"infinite spin", "1 6e-4 5e-4 5e-4 0 0 0 0 inf 0 1e-4", "omega: 'inf' is not finite"},
      {"NaN position", "1 nan 5e-4 5e-4 0 0 0 0 0 0 1e-4", "pos: 'nan' is not finite"},
  };
  for (const Case& c : cases) {
    test::TempDir dir;
    std::ofstream(dir / "start.extxyz") << two_particles(c.second_line);
    nlohmann::json job = {
        {"scene", {{"material", "glass_beads"}, {"n", 2}, {"friction", 0.3}}},
        {"protocol",
         {{"phi", 0.01}, {"rate", 1}, {"start", {{"kind", "extxyz"}, {"path", "start.extxyz"}}}}}};
    write_job(dir / "job.json", job);
    EXPECT_EQ(run("run " + dir / "job.json" + " --out " + dir / "out", dir / "log"), 2)
        << c.what << ": " << test::slurp(dir / "log");
    ASSERT_TRUE(std::filesystem::exists(dir / "out/result.json")) << c.what;
    const nlohmann::json r = read_json(dir / "out/result.json");
    EXPECT_EQ(r["status"], "error") << c.what;
    EXPECT_EQ(r["field"], "protocol.start.path") << c.what << ": " << r.dump();
    const std::string msg = r["message"];
    EXPECT_NE(msg.find("start.extxyz"), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << c.what << ": " << msg;
    // particle 1 is on line 4
    EXPECT_TRUE(msg.find(":4:") != std::string::npos || msg.find("line") != std::string::npos)
        << c.what << ": " << msg;
    EXPECT_EQ(run("validate " + dir / "job.json", dir / "vlog"), 2) << c.what;
    EXPECT_NE(test::slurp(dir / "vlog").find(c.says), std::string::npos)
        << c.what << ": " << test::slurp(dir / "vlog");
  }
}

TEST(WorkerCli, AnalyzeRefusesNonFiniteContactsNamingTheLine) {
  test::TempDir dir;
  write_job(dir / "job.json", small_job());
  ASSERT_EQ(run("run " + dir / "job.json" + " --out " + dir / "out", dir / "log"), 0);
  std::string csv = test::slurp(dir / "out/contacts.csv");
  const auto second_line = csv.find('\n', csv.find('\n') + 1);
  const auto comma = csv.rfind(',', second_line);
  csv.replace(comma + 1, second_line - comma - 1, "nan");  // ft_z of the first contact
  std::ofstream(dir / "out/contacts.csv") << csv;
  EXPECT_EQ(run("analyze " + dir / "out", dir / "alog"), 2);
  const std::string log = test::slurp(dir / "alog");
  EXPECT_NE(log.find("contacts.csv:2: ft_z: 'nan' is not finite"), std::string::npos) << log;
}

}  // namespace
}  // namespace jamlab
