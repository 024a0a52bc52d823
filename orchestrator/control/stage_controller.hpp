#pragma once
// A stage's controller turns persisted state into new jobs and state changes. reconcile() is
// idempotent and reads everything it needs from the database, so it serves both as the
// reaction to a finished job and as the rebuild after a restart.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "store/store.hpp"
#include "study/study.hpp"

namespace jamlab::orch {

struct StudyContext {
  const Study* study = nullptr;
  std::int64_t study_id = 0;
  std::map<std::string, std::int64_t> stage_ids;
};

// Job priorities: bisection probes sit on the critical path of everything after them.
inline constexpr int kPriorityGrid = 0;
inline constexpr int kPriorityScaling = 5;
inline constexpr int kPriorityProbe = 10;

class StageController {
 public:
  virtual ~StageController() = default;
  // Called inside the caller's transaction.
  virtual void reconcile(Store& store) = 0;
  // Jobs the stage will still create beyond those in the database (an estimate, for the ETA).
  virtual int expected_more_jobs(Store& store) { return 0; }
};

std::vector<std::unique_ptr<StageController>> make_controllers(const StudyContext& ctx);

}  // namespace jamlab::orch
