#pragma once
// The database side of a bisection stage's bisections (table bisections, one a history): the
// bracket and round each has reached, and the trunk job its probes branch from.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"
#include "logic/bisection.hpp"

namespace jamlab::orch {

struct BisectionRow {
  std::int64_t id = 0, history_id = 0;
  BisectionState state;
  nlohmann::json history_spec;  // as stored; the controller narrows it to its probes' history
  std::string label;            // the history's
};

// A job found by its hash, with what its result left behind.
struct JobOutput {
  std::int64_t job = 0;
  std::string state;
  std::optional<std::string> raw;       // the result's JSON, once there is a result
  std::optional<std::string> work_dir;  // of the attempt that wrote the result
};

class BisectionStore {
 public:
  explicit BisectionStore(Db& db) : db_(db) {}
  // The bisections of the stage's histories by id, or only those still running.
  std::vector<BisectionRow> of_stage(std::int64_t stage_id, bool running_only);
  bool exists(std::int64_t history_id);
  // Records the history's bisection in its first state (tolerance and max_probes from p);
  // returns its id.
  std::int64_t create(std::int64_t history_id, const BisectionState& state,
                      const BisectionParams& p);
  void save(std::int64_t id, const BisectionState& state);
  // The job with this hash (a bisection's trunk), if there is one.
  std::optional<JobOutput> job_output(const std::string& hash);

 private:
  Db& db_;
};

}  // namespace jamlab::orch
