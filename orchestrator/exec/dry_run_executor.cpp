#include "exec/dry_run_executor.hpp"

#include <ostream>

namespace jamlab::orch {

LaunchInfo DryRunExecutor::launch(const LaunchRequest& r) {
  out_ << worker_.string() << " run " << r.job_file.string() << " --out " << r.work_dir.string()
       << (r.threads > 1 ? " --threads " + std::to_string(r.threads) : std::string()) << "   # job "
       << r.job_hash.substr(0, 12) << "\n";
  return LaunchInfo{};
}

}  // namespace jamlab::orch
