#pragma once
// A scripted executor for tests: every launch asks a function what the attempt does, time
// advances one tick per wait(), and the attempt "writes" its result.json when it ends.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "exec/executor.hpp"

namespace jamlab::orch {

struct FakeOutcome {
  int exit_code = 0;
  std::optional<nlohmann::json> result;      // written as result.json when the attempt ends
  std::string raw_result;                    // written verbatim instead (corrupt files)
  std::map<std::string, std::string> files;  // other files (checkpoints): name -> content
  int ticks = 1;                             // wait() calls until it ends
  bool never_ends = false;                   // runs until the timeout kills it
};

class FakeExecutor : public Executor {
 public:
  using Script = std::function<FakeOutcome(const nlohmann::json& job, int attempt_number)>;
  explicit FakeExecutor(Script script) : script_(std::move(script)) {}
  std::string name() const override { return "fake"; }
  LaunchInfo launch(const LaunchRequest& request) override;
  std::vector<Completion> wait(std::chrono::milliseconds timeout) override;
  Reattach reattach(const AttemptRecord& attempt) override;
  void cancel(std::int64_t attempt_id) override { running_.erase(attempt_id); }
  int running() const override { return static_cast<int>(running_.size()); }

  // What the tests look at.
  std::vector<nlohmann::json> launched;  // job specs, in launch order
  std::vector<int> launched_attempt_numbers;
  int max_concurrent = 0;
  std::set<std::string> alive_hashes;  // attempts reattach() finds still running
  int reattached = 0;

 private:
  struct Run {
    FakeOutcome outcome;
    std::filesystem::path work_dir;
    double timeout_ticks = 0;
    int age = 0;
    bool adopted = false;
  };
  Script script_;
  std::map<std::int64_t, Run> running_;
};

}  // namespace jamlab::orch
