#include "prepared_packing.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/checkpoint.hpp"
#include "core/run_job.hpp"

namespace jamlab::bench {

Scene glass_beads(long long n, double mu, double phi) {
  nlohmann::json friction = std::isinf(mu) ? nlohmann::json("infinity") : nlohmann::json(mu);
  return {"glass_mu" + (std::isinf(mu) ? std::string("inf") : std::to_string(mu).substr(0, 3)) +
              "_n" + std::to_string(n),
          {{"scene", {{"material", "glass_beads"}, {"n", n}, {"seed", 1}, {"friction", friction}}},
           {"protocol",
            {{"phi", phi},
             // The same strain rate at every N (rate / L), so that every scale sees the same
             // compression and the preparation takes the same number of steps.
             {"rate", (std::isinf(mu) ? 20.0 : 100.0) * std::cbrt(static_cast<double>(n) / 1e4)},
             {"log_every", 100000},
             {"checkpoint_end", true},
             // The largest overlap of a fast compression grows with N (extreme values): at
             // N = 1e6 it passed 0.1 R near the end. The bench needs a packing, not validity.
             {"max_overlap_ratio", 0.3},
             {"relax", {{"window", 1000}, {"max_steps", 2000}}}}}}};
}

Scene silicone_droplets(long long n, double phi) {
  return {"droplets_n" + std::to_string(n),
          {{"scene", {{"material", "silicone_droplets"}, {"n", n}, {"seed", 1}}},
           {"protocol",
            {{"phi", phi},
             {"rate", 0.05},
             {"log_every", 100000},
             {"checkpoint_end", true},
             {"relax", {{"window", 1000}, {"max_steps", 2000}}}}}}};
}

System prepared(const Scene& scene, const std::string& cache_dir, JobSpec* spec) {
  *spec = parse_job(scene.job);
  const std::string dir = cache_dir + "/" + scene.name;
  const std::string path = dir + "/checkpoint-end.bin";
  if (!std::filesystem::exists(path)) {
    spdlog::info("preparing {} (cached in {})", scene.name, dir);
    const RunOutcome out = run_job(*spec, dir);
    if (out.status == contract::ResultStatus::unstable)
      throw std::runtime_error(scene.name + ": " + out.message);
  }
  return read_checkpoint(path);
}

}  // namespace jamlab::bench
