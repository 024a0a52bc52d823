#pragma once
#include <iosfwd>

#include "exec/executor.hpp"

namespace jamlab::orch {

// Prints the command each launch would run and runs nothing; the scheduler rolls back
// whatever it recorded, so a dry run leaves the database as it was.
class DryRunExecutor : public Executor {
 public:
  DryRunExecutor(std::filesystem::path worker, std::ostream& out)
      : worker_(std::move(worker)), out_(out) {}
  std::string name() const override { return "dry-run"; }
  LaunchInfo launch(const LaunchRequest& request) override;
  std::vector<Completion> wait(std::chrono::milliseconds) override { return {}; }
  Reattach reattach(const AttemptRecord&) override { return Reattach::gone; }
  void cancel(std::int64_t) override {}
  int running() const override { return 0; }
  bool executes() const override { return false; }

 private:
  std::filesystem::path worker_;
  std::ostream& out_;
};

}  // namespace jamlab::orch
