#include "orchestrator/fake_executor.hpp"

#include <fstream>

#include "contract/atomic_file.hpp"

namespace jamlab::orch {

LaunchInfo FakeExecutor::launch(const LaunchRequest& r) {
  std::ifstream in(r.job_file);
  nlohmann::json job = nlohmann::json::parse(in);
  launched.push_back(job);
  launched_attempt_numbers.push_back(r.attempt_number);
  Run run{script_(job, r.attempt_number), r.work_dir, r.timeout_s, 0, false};
  running_[r.attempt_id] = run;
  max_concurrent = std::max(max_concurrent, static_cast<int>(running_.size()));
  return LaunchInfo{"fakehost", 1000 + r.attempt_id, ""};
}

std::vector<Completion> FakeExecutor::wait(std::chrono::milliseconds) {
  std::vector<Completion> done;
  for (auto it = running_.begin(); it != running_.end();) {
    auto& run = it->second;
    ++run.age;
    Completion c;
    c.attempt_id = it->first;
    bool finished = false;
    // One tick stands for one second of timeout.
    if (run.timeout_ticks > 0 && run.age > run.timeout_ticks) {
      c.timed_out = true;
      finished = true;
    } else if (!run.outcome.never_ends && run.age >= run.outcome.ticks) {
      std::filesystem::create_directories(run.work_dir);
      for (const auto& [name, content] : run.outcome.files)
        contract::write_file_atomically(run.work_dir / name, content);
      if (run.outcome.result)
        contract::write_file_atomically(run.work_dir / "result.json", run.outcome.result->dump(2));
      else if (!run.outcome.raw_result.empty())
        contract::write_file_atomically(run.work_dir / "result.json", run.outcome.raw_result);
      if (!run.adopted) c.exit_code = run.outcome.exit_code;
      finished = true;
    }
    if (finished) {
      done.push_back(c);
      it = running_.erase(it);
    } else {
      ++it;
    }
  }
  return done;
}

Reattach FakeExecutor::reattach(const AttemptRecord& a) {
  if (!alive_hashes.count(a.job_hash)) return Reattach::gone;
  ++reattached;
  // The adopted process goes on as scripted; its exit status is lost with its parent.
  std::ifstream in(a.work_dir / "job.json");
  FakeOutcome o = script_(nlohmann::json::parse(in), a.number);
  running_[a.attempt_id] = Run{o, a.work_dir, 0, 0, true};
  return Reattach::adopted;
}

}  // namespace jamlab::orch
