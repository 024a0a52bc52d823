#pragma once
// Shared by the orchestrator tests: temporary directories and a fake physics for the fake
// executor (phi_c per force law, the paper's power laws above it).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "exec/local_executor.hpp"
#include "orchestrator/fake_executor.hpp"
#include "util/clock.hpp"

namespace jamlab::orch::test {

// $JAMLAB_SOURCE and $JAMLAB_BIN when set, else the paths jamlab_add_test compiles in.
inline std::filesystem::path source_dir() {
  const char* s = std::getenv("JAMLAB_SOURCE");
  return s ? s : JAMLAB_SOURCE_DIR;
}
inline std::filesystem::path bin_dir() {
  const char* b = std::getenv("JAMLAB_BIN");
  return b ? b : JAMLAB_BIN_DIR;
}

// A file's whole content ("" when it cannot be read).
// Waits for an event instead of sleeping a fixed time: true as soon as `happened()` holds,
// false after `limit`. A loaded machine then makes a test slower, never red.
template <class Predicate>
bool eventually(Predicate happened, std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!happened()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    ::usleep(10000);
  }
  return true;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Waits for every running attempt of `e`, at most `seconds`; their completions.
inline std::vector<Completion> wait_all(LocalExecutor& e, double seconds) {
  std::vector<Completion> all;
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (e.running() > 0 && std::chrono::steady_clock::now() < until)
    for (auto& c : e.wait(std::chrono::milliseconds(100))) all.push_back(c);
  return all;
}

// A clock that moves only when the test says so: timeouts, hang limits and grace periods then
// expire on an explicit step, whatever the load on the machine.
class ManualClock : public Clock {
 public:
  double now() const override { return t_; }
  void advance(double seconds) { t_ += seconds; }

 private:
  double t_ = now_seconds();
};

// A stop_dead_after hook (SchedulerOptions) that kills the run once n attempts are handled.
inline std::function<bool(int)> after(int n) {
  return [n](int handled) { return handled >= n; };
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "jamlab-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

inline double fake_phi_c(const nlohmann::json& job) {
  return job["scene"].value("force_law", "emulsion_linear").rfind("emulsion", 0) == 0 ? 0.645
                                                                                      : 0.60;
}

// A worker result as the contract describes it, deterministic in the job.
inline nlohmann::json fake_result(const nlohmann::json& job) {
  double phi = job["protocol"].value("phi", 0.6);
  double pc = fake_phi_c(job);
  bool jammed = phi > pc;
  double d = phi - pc;
  nlohmann::json r = {
      {"job", job},
      {"status", "converged"},
      {"classification", jammed ? "jammed" : "unjammed"},
      {"phi", phi},
      {"pressure", jammed ? 2.0e4 * std::pow(d, 1.25) : 0.0},
      {"z", jammed ? 6.0 + 8.0 * std::pow(d, 0.5) : 2.0},
      {"floater_fraction", jammed ? 0.02 : 0.6},
      {"steps", 1000},
      {"wall_time", 0.01},
      {"engine_version", "0.1.0"},
      {"git_commit", "fake"},
      {"measurements",
       {{"z_distribution",
         {{"edges", {0, 1, 2, 3}}, {"values", {0.1, 0.5, 0.4}}, {"counts", {1, 5, 4}}}},
        {"gamma", 0.7}}}};
  return r;
}

inline FakeOutcome fake_ok(const nlohmann::json& job, int /*attempt*/) {
  FakeOutcome o;
  o.result = fake_result(job);
  return o;
}

// A two-history study: bisection + scaling (and optionally a grid), tiny.
inline nlohmann::json small_study(bool with_grid = false) {
  nlohmann::json s = {{"name", "small"},
                      {"seed", 7},
                      {"base", {{"scene", {{"n", 64}}}, {"protocol", {{"rate", 0.01}}}}},
                      {"execution", {{"max_attempts", 3}, {"timeout_s", 100}}},
                      {"stages",
                       {{{"name", "phi_c"},
                         {"kind", "bisection"},
                         {"axes", {{"scene.force_law", {"emulsion_linear", "hertz_mindlin"}}}},
                         {"lo", 0.55},
                         {"hi", 0.70},
                         {"tolerance", 0.01},
                         {"max_probes", 10}},
                        {{"name", "scaling"},
                         {"kind", "scaling"},
                         {"bisection", "phi_c"},
                         {"dphi", {{"min", 0.001}, {"max", 0.05}, {"count", 6}}}}}}};
  if (with_grid)
    s["stages"].push_back(
        {{"name", "grid"},
         {"kind", "grid"},
         {"axes", {{"protocol.phi", {0.60, 0.62, 0.64}}, {"protocol.rate", {0.01, 0.1}}}}});
  return s;
}

}  // namespace jamlab::orch::test
