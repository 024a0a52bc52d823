#pragma once
// The database side of one bisection's probes (table bisection_probes): which job answers
// each phi of each round, whether it came out jammed, and which answers contradict others.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

struct ProbeRow {
  double phi = 0;
  std::int64_t job = 0;
  std::optional<std::int64_t> jammed;  // 1, 0, or not yet read from the job's result
  std::string job_state;               // pending, running, done, failed
  int round = 0;
  std::string job_spec;  // canonical JSON
};

class ProbeStore {
 public:
  explicit ProbeStore(Db& db) : db_(db) {}
  // Every probe of the bisection, by round and phi.
  std::vector<ProbeRow> probes(std::int64_t bisection_id);
  // The job answers the probe at (round, phi); a probe already there keeps its job.
  void add(std::int64_t bisection_id, int round, double phi, std::int64_t job_id);
  // The probe at (round, phi) is answered by another job from now on.
  void set_job(std::int64_t bisection_id, int round, double phi, std::int64_t job_id);
  void set_jammed(std::int64_t bisection_id, int round, double phi, bool jammed);
  void mark_anomaly(std::int64_t bisection_id, int round, double phi);

 private:
  Db& db_;
};

}  // namespace jamlab::orch
